#pragma once
// JUnit XML, the test report format that GitLab, Jenkins and GitHub (through its test-report
// actions) read: <testsuites><testsuite><testcase>, a <failure message type> or <skipped> child.

#include <string>
#include <utility>
#include <vector>
#include "contract_names.h"

namespace tausynth::cli {

struct JunitCase {
  enum class Status { kPassed, kFailed, kSkipped };
  std::string name;
  std::string classname;
  Status status = Status::kPassed;
  std::string type;     ///< failure kind: "uncertified", "margin", "missing", "duplicated", "foreign", "regression"
  std::string message;  ///< one line: the reason and the margin
  std::string details;  ///< the element's text
  double time_s = 0.0;
};

/// XML 1.0 text or attribute value: & < > " ' escaped, characters XML cannot carry dropped.
std::string XmlEscape(const std::string& text);

/// A whole report: one <testsuite name=suite> inside <testsuites>, with <properties>.
std::string JunitXml(const std::string& suite, const std::vector<JunitCase>& cases,
                     const std::vector<std::pair<std::string, std::string>>& properties = {});

}  // namespace tausynth::cli
