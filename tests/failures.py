"""The list of what failed in a `make test` run, from the stage logs.

    python3 tests/failures.py LOG_DIR STAGE...

`make test` runs every stage to the end and logs each to LOG_DIR/STAGE.log,
with LOG_DIR/STAGE.failed beside a stage that failed. This prints the failed
stages and, from their logs, the cargo test targets, Rust tests, Python tests
and freshness checks that failed, so that one run shows every failure.
"""

import os
import re
import sys

# cargo test --no-fail-fast: "test path::name ... FAILED" per test, and at the
# end "error: N targets failed:" followed by one "    `-p crate --test name`" line each.
RUST_TEST = re.compile(r"^test (\S+) \.\.\. FAILED$")
RUST_TARGET = re.compile(r"^\s+`(-p \S+ .*)`$")
# pytest -rf: "FAILED codegen/tests/file.py::test - message".
PYTHON_TEST = re.compile(r"^FAILED (\S+)")
COMPILE_ERROR = re.compile(r"^error(\[E\d+\])?: ")


def failures(stage, text):
    """The failed items a stage's log names, as display lines."""
    lines = text.splitlines()
    found = []
    if stage == "test-rust":
        in_targets = False
        for line in lines:
            if match := RUST_TEST.match(line):
                found.append(f"rust test {match.group(1)}")
            elif re.match(r"^error: \d+ targets? failed:$", line):
                in_targets = True
            elif in_targets and (match := RUST_TARGET.match(line)):
                found.append(f"cargo test {match.group(1)}")
            else:
                in_targets = False
    elif stage == "test-python":
        found = [f"python test {m.group(1)}" for m in map(PYTHON_TEST.match, lines) if m]
    if not found:
        # A stage that fails without a test list (format, clippy, a compile
        # error, a stale artefact): its error lines.
        errors = [line for line in lines if COMPILE_ERROR.match(line) or "stale" in line or "Diff in" in line]
        found = errors[:20] or ["(see its log)"]
    return found


def main(log_dir, stages):
    failed = [s for s in stages if os.path.exists(os.path.join(log_dir, f"{s}.failed"))]
    print()
    if not failed:
        print(f"make test: all {len(stages)} stages passed ({', '.join(stages)})")
        return
    print(f"make test: {len(failed)} of {len(stages)} stages failed: {', '.join(failed)}")
    for stage in failed:
        path = os.path.join(log_dir, f"{stage}.log")
        try:
            with open(path, encoding="utf-8", errors="replace") as log:
                text = log.read()
        except OSError:
            text = ""
        print(f"  {stage} ({path}):")
        for item in failures(stage, text):
            print(f"    {item}")


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2:])
