// The pieces behind sweep, merge and check: reading JSON Lines back after a kill, the grid's index
// order and hashes, the audit of lines against a grid, and XML escaping for JUnit.
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "../common/test_temp_dir.h"
#include "tausynth/contract/config.h"
#include "tausynth/contract/design_file.h"
#include "tausynth/contract/errors.h"
#include "junit.h"
#include "tausynth/contract/sweep_io.h"
#include "tausynth/contract/sweep_plan.h"

namespace tausynth::contract {
namespace {

using test_support::TestTempDir;

std::string Write(const TestTempDir& dir, const std::string& name, const std::string& text) {
  const std::string p = dir.File(name);
  std::ofstream(p, std::ios::binary) << text;
  return p;
}

TEST(ReadJsonl, DropsOnlyAPartialLastLine) {
  const TestTempDir dir;
  JsonlFile f = ReadJsonl(Write(dir, "a.jsonl", "{\"a\":1}\n\n{\"a\":2}\n{\"a\":3,\"b\":[1,"));
  ASSERT_EQ(f.lines.size(), 2u);
  EXPECT_EQ(f.lines[1].value["a"], 2);
  EXPECT_EQ(f.lines[1].line, 3);
  EXPECT_TRUE(f.dropped_partial_line);
  EXPECT_EQ(f.partial_line, 4);
  EXPECT_EQ(f.complete_bytes, std::string("{\"a\":1}\n\n{\"a\":2}\n").size());
  // A whole last object without its newline is kept (a prefix of an object is never one).
  f = ReadJsonl(Write(dir, "b.jsonl", "{\"a\":1}\n{\"a\":2}"));
  EXPECT_EQ(f.lines.size(), 2u);
  EXPECT_FALSE(f.dropped_partial_line);
  EXPECT_TRUE(f.missing_newline);
  // A bad line that is not the last is bad input, with its line.
  try {
    ReadJsonl(Write(dir, "c.jsonl", "{\"a\":1}\n{\"a\"\n{\"a\":3}\n"));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 2);
  }
  EXPECT_THROW(ReadJsonl(Write(dir, "d.jsonl", "[1, 2]\n{\"a\":1}\n")), InputError);
}

TEST(SweepGrid, IndexOrderCoordinatesAndHashes) {
  const TestTempDir dir;
  const std::string p = Write(dir, "s.toml",
                              "[plant]\ntype = \"quarter_car\"\n[sweep]\ngamma = [9.0, 11.0]\ntau_bar = [0.01, 0.02, 0.03]\n"
                              "ks = [40000.0, 45000.0]\n");
  const Config c = LoadConfig(p);
  const SweepGrid g(c);
  ASSERT_EQ(g.size(), 12);
  // ks outermost, then alpha, beta (single), gamma, tau_bar fastest.
  EXPECT_EQ(g.Point(0), nlohmann::json::parse(R"({"index":0,"ks":40000.0,"alpha":21.0,"beta":42.0,"gamma":9.0,"tau_bar_s":0.01})"));
  EXPECT_EQ(g.Point(11), nlohmann::json::parse(R"({"index":11,"ks":45000.0,"alpha":21.0,"beta":42.0,"gamma":11.0,"tau_bar_s":0.03})"));
  EXPECT_DOUBLE_EQ(g.Value(4, "gamma"), 11.0);
  EXPECT_DOUBLE_EQ(g.Value(4, "tau_bar_s"), 0.02);
  EXPECT_DOUBLE_EQ(g.PointConfig(7).plant.quarter_car.ks_N_per_m, 45000.0);
  EXPECT_NEAR(g.PointConfig(7).plant.dynamics.A(2, 0), -45000.0 / 972.2, 1e-12);
  EXPECT_EQ(g.Describe(1), "ks=40000.0 alpha=21.0 beta=42.0 gamma=9.0 tau_bar_s=0.02");
  EXPECT_EQ(SweepGrid::Key(g.Point(3)), SweepGrid::Key(nlohmann::json::parse(R"({"index":99,"ks":40000.0,"alpha":21.0,"beta":42.0,"gamma":11.0,"tau_bar_s":0.01})")));
  // The hash follows the grid and the result-changing settings, not comments or swept base values.
  const std::string same = Write(dir, "same.toml",
                                 "# a comment\n[plant]\ntype = \"quarter_car\"\nks = 1.0e5\n[sweep]\ngamma = [9.0, 11.0]\n"
                                 "tau_bar = [0.01, 0.02, 0.03]\nks = [40000.0, 45000.0]\n");
  EXPECT_EQ(SweepGrid(LoadConfig(same)).grid_hash(), g.grid_hash());
  const std::string other = Write(dir, "other.toml",
                                  "[plant]\ntype = \"quarter_car\"\nms = 900.0\n[sweep]\ngamma = [9.0, 11.0]\n"
                                  "tau_bar = [0.01, 0.02, 0.03]\nks = [40000.0, 45000.0]\n");
  EXPECT_NE(SweepGrid(LoadConfig(other)).grid_hash(), g.grid_hash());
  const std::string order = Write(dir, "order.toml",
                                  "[plant]\ntype = \"quarter_car\"\n[sweep]\ngamma = [11.0, 9.0]\n"
                                  "tau_bar = [0.01, 0.02, 0.03]\nks = [40000.0, 45000.0]\n");
  EXPECT_NE(SweepGrid(LoadConfig(order)).grid_hash(), g.grid_hash()) << "another order is another index map";
  SweepRunOptions a, b;
  b.solver.seed = 2;
  EXPECT_NE(JsonHash(OptionsJson(a)), JsonHash(OptionsJson(b)));
}

TEST(AuditSweep, MissingDuplicatedForeign) {
  const TestTempDir dir;
  const SweepGrid g(LoadConfig(Write(dir, "s.toml", "[plant]\ntype = \"quarter_car\"\n[sweep]\ngamma = [9.0, 11.0, 15.0]\n")));
  const nlohmann::json h = SweepLineHeader(g, SweepRunOptions{});
  auto line = [&](long i, int no) {
    nlohmann::json j = h;
    j["point"] = g.Point(i);
    return JsonlLine{j, "f.jsonl", no};
  };
  std::vector<JsonlLine> lines = {line(0, 1), line(2, 2), line(0, 3)};
  JsonlLine moved = line(1, 4);
  moved.value["point"]["gamma"] = 10.0;
  lines.push_back(moved);
  JsonlLine other = line(1, 5);
  other.value["grid_hash"] = "sha256:0";
  lines.push_back(other);
  JsonlLine tampered = line(2, 6);  // grid_hash and coordinates right, the plant not
  tampered.value["plant"] = PlantToJson(g.PointConfig(2).plant);
  tampered.value["plant"]["A"][2][0] = -1.0;
  lines.push_back(tampered);
  const SweepAudit a = AuditSweep(g, lines);
  EXPECT_EQ(a.missing, std::vector<long>{1});
  ASSERT_EQ(a.duplicated.size(), 1u);
  EXPECT_EQ(a.duplicated[0].index, 0);
  EXPECT_EQ(a.duplicated[0].where, (std::vector<std::string>{"f.jsonl:1", "f.jsonl:3"}));
  ASSERT_EQ(a.foreign.size(), 3u);
  EXPECT_EQ(a.foreign[0].where, "f.jsonl:4");
  EXPECT_NE(a.foreign[0].reason.find("coordinates"), std::string::npos);
  EXPECT_NE(a.foreign[1].reason.find("grid_hash"), std::string::npos);
  EXPECT_EQ(a.foreign[2].where, "f.jsonl:6");
  EXPECT_NE(a.foreign[2].reason.find("its plant is not the one the config gives"), std::string::npos);
  EXPECT_FALSE(a.ok());
  // A shard: only its points are expected; another shard's point is foreign to it.
  const SweepAudit s = AuditSweep(g, {line(1, 1), line(0, 2)}, ParseShard("1/3"));
  EXPECT_TRUE(s.missing.empty());
  ASSERT_EQ(s.foreign.size(), 1u);
  EXPECT_NE(s.foreign[0].reason.find("not in shard 1/3"), std::string::npos);
}

TEST(Junit, EscapesWhatXmlCannotCarry) {
  using cli::JunitCase;
  using cli::JunitXml;
  EXPECT_EQ(cli::XmlEscape("a&b<c>\"d'\x01\te"), "a&amp;b&lt;c&gt;&quot;d&apos;\te");
  JunitCase c;
  c.name = "point 0: gamma=4.0 <bad>";
  c.classname = "tausynth.check.x";
  c.status = JunitCase::Status::kFailed;
  c.type = "uncertified";
  c.message = "margin -1 & worse";
  const std::string xml = JunitXml("suite", {c, JunitCase{}});
  EXPECT_NE(xml.find("tests=\"2\" failures=\"1\""), std::string::npos) << xml;
  EXPECT_NE(xml.find("name=\"point 0: gamma=4.0 &lt;bad&gt;\""), std::string::npos) << xml;
  EXPECT_NE(xml.find("message=\"margin -1 &amp; worse\" type=\"uncertified\""), std::string::npos) << xml;
}

}  // namespace
}  // namespace tausynth::contract
