# A GitHub Actions workflow: build tausynth, run the sweep, gate on the baseline, publish the
# JUnit report. Copy it to .github/workflows/tausynth-gate.yml in a clone of tausynth (or of a
# project that vendors it) and adjust the paths to your sweep and its baseline.
name: tausynth gate

on:
  push:
  pull_request:

jobs:
  sweep-gate:
    runs-on: ubuntu-latest
    # Debian bookworm has every package tausynth needs (scripts/setup installs them).
    container: debian:bookworm
    timeout-minutes: 90
    steps:
      - name: Tools for the checkout
        run: apt-get update -qq && apt-get install -y -qq git ca-certificates
      - uses: actions/checkout@v4
      - name: Build tausynth
        run: TAUSYNTH_JOBS="$(nproc)" scripts/setup
      - name: Sweep
        run: |
          build/cli/tausynth sweep -c data/examples/ci/sweep.toml -o sweep.jsonl --jobs "$(nproc)"
      - name: Gate on the baseline
        run: |
          build/cli/tausynth check -c data/examples/ci/sweep.toml sweep.jsonl \
            --baseline data/examples/ci/baseline.jsonl --max-margin-drop 0.5 --junit report.xml
      - name: Keep the sweep and the report
        if: always()
        uses: actions/upload-artifact@v4
        with:
          name: tausynth-sweep
          path: |
            sweep.jsonl
            report.xml
      - name: Publish the JUnit report
        if: always()
        uses: mikepenz/action-junit-report@v4
        with:
          report_paths: report.xml
          check_name: tausynth check
