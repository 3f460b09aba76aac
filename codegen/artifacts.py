"""Committed generated files: write only what changed, check freshness, and the
`--out DIR` / `--check DIR` command line shared by the exporters
(`export.py` for the IR, `export_c.py` for CasADi's C benchmark anchor).
"""

import argparse
import os
import subprocess
import sys
import tempfile

FIX_HINT = "run `make generate`"


def _owned_files(directory, suffixes):
    return sorted(name for name in os.listdir(directory) if name.endswith(suffixes))


def write_files(directory, files, suffixes, log=print):
    """Write `{name: text}` into `directory`, only files whose text changed.

    Files ending in one of `suffixes` that `files` does not name are stale and
    removed, so a write always fixes what `check_files` reports.
    """
    os.makedirs(directory, exist_ok=True)
    for name in _owned_files(directory, suffixes):
        if name not in files:
            os.remove(os.path.join(directory, name))
            log(f"removed {os.path.join(directory, name)}")
    for name, text in files.items():
        path = os.path.join(directory, name)
        data = text.encode("utf-8")
        if os.path.exists(path):
            with open(path, "rb") as existing:
                if existing.read() == data:
                    continue
        with open(path, "wb") as out:
            out.write(data)
        log(f"wrote {path}")


REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


class InvalidArtifact(Exception):
    """The Rust parser rejected a file the derivation wrote; the message is its error."""


def rust_check(files):
    """Run the IR's one validator, the Rust parser (`dronegen-ir-check`), on `{name: text}`.

    Raises `InvalidArtifact` with the parser's messages when it rejects any file.
    The files are written to a temporary folder, so nothing is left behind.
    """
    # A built `dronegen-ir-check` (`make test` passes the one its Rust stage
    # built, so that this stage does not build it again), else cargo's.
    binary = os.environ.get("DRONEGEN_IR_CHECK")
    if binary and os.path.isfile(binary):
        command = [binary]
    else:
        cargo = os.environ.get("CARGO", "cargo")
        command = [cargo, "run", "--quiet", "-p", "dronegen-emit", "--bin", "dronegen-ir-check", "--"]
    with tempfile.TemporaryDirectory() as folder:
        paths = []
        for name, text in sorted(files.items()):
            path = os.path.join(folder, name)
            with open(path, "wb") as out:
                out.write(text.encode("utf-8"))
            paths.append(path)
        result = subprocess.run(
            [*command, *paths],
            cwd=REPO, capture_output=True, text=True,
        )
    if result.returncode != 0:
        message = (result.stderr or result.stdout).strip().replace(folder + os.sep, "")
        raise InvalidArtifact(message)


def check_files(directory, render, suffixes):
    """Messages for every file in `directory` that differs from a fresh `render()`; empty when up to date.

    The fresh files are written to a temporary folder first, so the check sees
    exactly the bytes a write would produce.
    """
    problems = []
    with tempfile.TemporaryDirectory() as fresh_dir:
        write_files(fresh_dir, render(), suffixes, log=lambda _message: None)
        fresh = _owned_files(fresh_dir, suffixes)
        present = _owned_files(directory, suffixes) if os.path.isdir(directory) else []
        for name in sorted(set(fresh) | set(present)):
            path = os.path.join(directory, name)
            if name not in present:
                problems.append(f"{path} is missing: {FIX_HINT}")
            elif name not in fresh:
                problems.append(f"{path} is not written by the derivation: {FIX_HINT} (it removes stale files)")
            else:
                with open(path, "rb") as a, open(os.path.join(fresh_dir, name), "rb") as b:
                    if a.read() != b.read():
                        problems.append(f"{path} is not up to date: {FIX_HINT}")
    return problems


def main(description, what, write, check, argv=None):
    """`--out DIR` calls `write(DIR)`; `--check DIR` prints `check(DIR)`'s problems and exits 1 on any."""
    parser = argparse.ArgumentParser(description=description)
    mode = parser.add_mutually_exclusive_group(required=True)
    mode.add_argument("--out", metavar="DIR", help=f"write the {what} into DIR")
    mode.add_argument("--check", metavar="DIR", help=f"fail unless the {what} in DIR are up to date")
    args = parser.parse_args(argv)
    try:
        if args.out is not None:
            write(os.path.normpath(args.out))
            return 0
        directory = os.path.normpath(args.check)
        problems = check(directory)
    except InvalidArtifact as error:
        print(f"error: the derivation wrote an invalid file: {error}", file=sys.stderr)
        return 1
    for problem in problems:
        print(problem, file=sys.stderr)
    if problems:
        return 1
    print(f"{directory}: {what} are up to date")
    return 0
