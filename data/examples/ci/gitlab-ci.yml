# A GitLab CI job: build tausynth, run the sweep, gate on the baseline; GitLab reads the JUnit
# report into the merge request. Copy it into .gitlab-ci.yml of a clone of tausynth (or of a
# project that vendors it) and adjust the paths to your sweep and its baseline.
stages:
  - test

tausynth-gate:
  stage: test
  # Debian bookworm has every package tausynth needs (scripts/setup installs them).
  image: debian:bookworm
  timeout: 90m
  script:
    - TAUSYNTH_JOBS="$(nproc)" scripts/setup
    - build/cli/tausynth sweep -c data/examples/ci/sweep.toml -o sweep.jsonl --jobs "$(nproc)"
    - >
      build/cli/tausynth check -c data/examples/ci/sweep.toml sweep.jsonl
      --baseline data/examples/ci/baseline.jsonl --max-margin-drop 0.5 --junit report.xml
  artifacts:
    when: always
    paths:
      - sweep.jsonl
      - report.xml
    reports:
      junit: report.xml
