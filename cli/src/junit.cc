#include "junit.h"

#include <cstdio>
#include <sstream>

namespace tausynth::cli {

std::string XmlEscape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (unsigned char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default:
        // XML 1.0 allows no control characters but tab, newline and carriage return.
        if (c < 0x20 && c != '\t' && c != '\n' && c != '\r') continue;
        out += static_cast<char>(c);
    }
  }
  return out;
}

std::string JunitXml(const std::string& suite, const std::vector<JunitCase>& cases,
                     const std::vector<std::pair<std::string, std::string>>& properties) {
  int failures = 0, skipped = 0;
  double time = 0.0;
  for (const JunitCase& c : cases) {
    failures += c.status == JunitCase::Status::kFailed;
    skipped += c.status == JunitCase::Status::kSkipped;
    time += c.time_s;
  }
  auto num = [](double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.6f", v);
    return std::string(b);
  };
  std::ostringstream s;
  s << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  s << "<testsuites name=\"" << XmlEscape(suite) << "\" tests=\"" << cases.size() << "\" failures=\"" << failures
    << "\" errors=\"0\" skipped=\"" << skipped << "\" time=\"" << num(time) << "\">\n";
  s << "  <testsuite name=\"" << XmlEscape(suite) << "\" tests=\"" << cases.size() << "\" failures=\"" << failures
    << "\" errors=\"0\" skipped=\"" << skipped << "\" time=\"" << num(time) << "\">\n";
  if (!properties.empty()) {
    s << "    <properties>\n";
    for (const auto& [k, v] : properties)
      s << "      <property name=\"" << XmlEscape(k) << "\" value=\"" << XmlEscape(v) << "\"/>\n";
    s << "    </properties>\n";
  }
  for (const JunitCase& c : cases) {
    s << "    <testcase name=\"" << XmlEscape(c.name) << "\" classname=\"" << XmlEscape(c.classname) << "\" time=\""
      << num(c.time_s) << "\"";
    if (c.status == JunitCase::Status::kPassed) {
      s << "/>\n";
      continue;
    }
    s << ">\n";
    if (c.status == JunitCase::Status::kFailed)
      s << "      <failure message=\"" << XmlEscape(c.message) << "\" type=\"" << XmlEscape(c.type) << "\">"
        << XmlEscape(c.details) << "</failure>\n";
    else
      s << "      <skipped message=\"" << XmlEscape(c.message) << "\"/>\n";
    s << "    </testcase>\n";
  }
  s << "  </testsuite>\n</testsuites>\n";
  return s.str();
}

}  // namespace tausynth::cli
