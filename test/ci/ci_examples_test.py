#!/usr/bin/env python3
"""The CI examples in data/examples/ci/ are valid and do what they say.

For github-actions.yml and gitlab-ci.yml: the YAML parses (PyYAML), the structure is the one each
service reads (jobs and steps; a job with script and a JUnit report), the commands that build
tausynth, run the sweep and gate on `check --baseline --junit` are there, every shell block passes
`bash -n`, and the commands after the build, run in a scratch folder against this build, exit 0
and write a JUnit report with one test case per grid point.
Usage: ci_examples_test.py TAUSYNTH_BINARY SOURCE_DIR
"""
import os
import shutil
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET

import yaml


def check(cond, what):
    if not cond:
        raise AssertionError(what)


def bash_syntax(script, where):
    r = subprocess.run(["bash", "-n"], input=script, text=True, capture_output=True)
    check(r.returncode == 0, f"{where}: bash -n failed: {r.stderr}")


def run_gate(commands, binary, source, where):
    """Run the commands after scripts/setup in a scratch folder laid out like the repository."""
    work = tempfile.mkdtemp(prefix="tausynth_ci_example_")
    try:
        os.makedirs(os.path.join(work, "build", "cli"))
        os.symlink(binary, os.path.join(work, "build", "cli", "tausynth"))
        os.symlink(os.path.join(source, "data"), os.path.join(work, "data"))
        for c in commands:
            r = subprocess.run(["bash", "-euo", "pipefail", "-c", c], cwd=work, text=True, capture_output=True)
            check(r.returncode == 0, f"{where}: `{c}` exited {r.returncode}:\n{r.stdout}\n{r.stderr}")
        root = ET.parse(os.path.join(work, "report.xml")).getroot()
        cases = root.findall("./testsuite/testcase")
        check(len(cases) == 6, f"{where}: {len(cases)} test cases in report.xml, expected the 6 grid points")
        check(all(c.find("failure") is None for c in cases), f"{where}: a test case failed")
        skipped = [c.get("name") for c in cases if c.find("skipped") is not None]
        check(len(skipped) == 2 and all("gamma=4.0" in s for s in skipped),
              f"{where}: the known-infeasible gamma = 4 points should be allowed (skipped): {skipped}")
    finally:
        shutil.rmtree(work, ignore_errors=True)


def main(binary, source):
    ci = os.path.join(source, "data", "examples", "ci")

    # GitHub Actions.
    gh = yaml.safe_load(open(os.path.join(ci, "github-actions.yml")))
    triggers = gh.get("on", gh.get(True))  # YAML 1.1 reads a bare `on` as true
    check(triggers is not None and "pull_request" in triggers, "github: no pull_request trigger")
    job = gh["jobs"]["sweep-gate"]
    check("runs-on" in job and isinstance(job["steps"], list), "github: the job needs runs-on and steps")
    runs = [s["run"] for s in job["steps"] if "run" in s]
    uses = [s["uses"] for s in job["steps"] if "uses" in s]
    check(any(u.startswith("actions/checkout@") for u in uses), "github: no checkout")
    check(any("scripts/setup" in r for r in runs), "github: no build (scripts/setup)")
    check(any("tausynth sweep" in r for r in runs), "github: no sweep")
    gate = [r for r in runs if "tausynth check" in r]
    check(gate and "--baseline" in gate[0] and "--junit report.xml" in gate[0], "github: no check --baseline --junit")
    check(any(s.get("if") == "always()" and "report.xml" in str(s.get("with", {})) for s in job["steps"]),
          "github: the report is not kept when the gate fails")
    for i, r in enumerate(runs):
        bash_syntax(r, f"github step {i}")
    run_gate([r for r in runs if "tausynth" in r], binary, source, "github")

    # GitLab CI.
    gl = yaml.safe_load(open(os.path.join(ci, "gitlab-ci.yml")))
    job = gl["tausynth-gate"]
    check(job["stage"] in gl["stages"], "gitlab: the job's stage is not declared")
    script = job["script"]
    check(isinstance(script, list) and all(isinstance(c, str) for c in script), "gitlab: script must be a list of commands")
    check(any("scripts/setup" in c for c in script), "gitlab: no build (scripts/setup)")
    check(any("tausynth sweep" in c for c in script), "gitlab: no sweep")
    gate = [c for c in script if "tausynth check" in c]
    check(gate and "--baseline" in gate[0] and "--junit report.xml" in gate[0], "gitlab: no check --baseline --junit")
    check(job["artifacts"]["reports"]["junit"] == "report.xml", "gitlab: the JUnit report is not declared")
    check(job["artifacts"]["when"] == "always", "gitlab: the report is not kept when the gate fails")
    for i, c in enumerate(script):
        bash_syntax(c, f"gitlab script {i}")
    run_gate([c for c in script if "tausynth" in c], binary, source, "gitlab")
    print("ci examples: github-actions.yml and gitlab-ci.yml parse, and their gate passes on the baseline")


if __name__ == "__main__":
    if len(sys.argv) != 3:
        print(__doc__, file=sys.stderr)
        sys.exit(2)
    try:
        main(os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2]))
    except AssertionError as e:
        print(f"ci examples: {e}", file=sys.stderr)
        sys.exit(1)
