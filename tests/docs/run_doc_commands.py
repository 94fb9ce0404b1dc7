#!/usr/bin/python3
"""Every heli-hil command of a page of the guide, run as written (the tests docs.commands.*).

The commands are the lines of the page's ```sh blocks that start with heli-hil or
heli-hil-onboard (or build/release/ before them); ```text blocks are synopses and records, and
other lines (./hil.sh, ctest) are CI's own. They run in order, each in a scratch folder that
holds the repository's data folders and build/release, with the programs on the PATH. A command
that flies (run, sweep, montecarlo, campaign, envelope) gets --set duration_s=D: its scenario's
last event or fault and a second more, two seconds at least. A command ending in & runs in the
background until the block's `wait`. A command passes when it exits 0, or 1 (a criterion failed:
a short flight may miss one), or the code its trailing comment names ("# exit 2: ...").
"""
import argparse
import math
import os
import re
import shlex
import subprocess
import sys
import time
from pathlib import Path

PROGRAMS = {"heli-hil", "heli-hil-onboard", "build/release/heli-hil", "build/release/heli-hil-onboard"}
FLYING = {"run", "sweep", "montecarlo", "campaign", "envelope"}
DATA = ["scenarios", "scenes", "campaigns", "examples"]
TIMEOUT_S = 600


def sh_blocks(text):
    """The lines of every ```sh block, continuations joined."""
    blocks, block, inside = [], None, False
    for line in text.splitlines():
        if line.startswith("```"):
            if inside:
                blocks.append(block)
                inside = False
            elif line.strip() == "```sh":
                block, inside = [], True
            continue
        if inside:
            if block and block[-1].endswith("\\"):
                block[-1] = block[-1][:-1] + " " + line.strip()
            else:
                block.append(line.strip())
    return blocks


def split_comment(line):
    """The command and its trailing comment (a # outside quotes)."""
    quote = None
    for i, c in enumerate(line):
        if quote:
            quote = None if c == quote else quote
        elif c in "'\"":
            quote = c
        elif c == "#" and (i == 0 or line[i - 1] == " "):
            return line[:i].strip(), line[i + 1:].strip()
    return line.strip(), ""


def times_in(text):
    return [float(x) for x in re.findall(r"\b(?:at_s|until_s)\s*:\s*([0-9.]+)", text)]


def scenario_files(work, words):
    """The scenario files a flying command reads: its own, or a campaign file's."""
    paths = [work / w for w in words[2:] if w.endswith(".yaml") and not w.startswith("-")][:1]
    if words[1] == "campaign" and paths and paths[0].is_file():
        text = paths[0].read_text()
        named = re.findall(r"^scenarios?:\s*\[?([^\]\n#]+)", text, re.MULTILINE)
        names = [n.strip() for part in named for n in part.split(",")]
        paths = [paths[0].parent / n for n in names if n]
    return [p for p in paths if p.is_file()]


def short_duration(work, words, line):
    """Seconds to fly: the last scripted time and a second more, at least 2."""
    last = times_in(line)
    for path in scenario_files(work, words):
        last += times_in(path.read_text())
    return max(2, math.ceil(max(last, default=0.0) + 1.0))


def prepare(command, work):
    """The words to run, and the exit codes that pass."""
    text, comment = split_comment(command)
    background = text.endswith("&")
    words = shlex.split(text.rstrip("&").strip())
    words[0] = os.path.basename(words[0])
    expected = {0, 1}
    found = re.match(r"exit (\d+)", comment)
    if found:
        expected = {int(found.group(1))}
    batch_tool = words[1:2] == ["campaign"] and words[2:3] in (["status"], ["collect"])
    if words[0] == "heli-hil" and len(words) > 1 and words[1] in FLYING and not batch_tool:
        words += ["--set", f"duration_s={short_duration(work, words, text)}"]
    return words, expected, background


def wait_until_listening(process, log):
    """A simulation that waits for an on-board computer says so: the next line may then connect."""
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and process.poll() is None:
        if "waiting for the on-board computer" in log.read_text():
            return
        time.sleep(0.1)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--source", required=True, help="the repository")
    parser.add_argument("--build", required=True, help="the build folder with heli-hil and heli-hil-onboard")
    parser.add_argument("--work", required=True, help="a scratch folder (emptied)")
    parser.add_argument("page", help="README.md or docs/NAME.md")
    args = parser.parse_args()
    source, build, work = Path(args.source).resolve(), Path(args.build).resolve(), Path(args.work)
    subprocess.run(["rm", "-rf", str(work)], check=True)
    (work / "build").mkdir(parents=True)
    for d in DATA:
        (work / d).symlink_to(source / d)
    (work / "build" / "release").symlink_to(build)
    env = dict(os.environ, PATH=f"{build}:{os.environ['PATH']}")
    failures, ran = [], 0
    for block in sh_blocks((source / args.page).read_text()):
        background = []
        for line in block:
            command, _ = split_comment(line)
            if command == "wait":
                for words, expected, process, log in background:
                    rc = process.wait(TIMEOUT_S)
                    if rc not in expected:
                        failures.append((" ".join(words), rc, log.read_text()[-3000:]))
                background = []
                continue
            first = shlex.split(command)[0] if command else ""
            if first not in PROGRAMS:
                if command:
                    print(f"not run (not heli-hil): {command}")
                continue
            words, expected, in_background = prepare(line, work)
            ran += 1
            print(f"$ {' '.join(shlex.quote(w) for w in words)}", flush=True)
            if in_background:
                log = work / f"background_{ran}.log"
                process = subprocess.Popen(words, cwd=work, env=env, stdout=log.open("w"), stderr=subprocess.STDOUT)
                background.append((words, expected, process, log))
                wait_until_listening(process, log)
                continue
            start = time.monotonic()
            done = subprocess.run(words, cwd=work, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                  text=True, timeout=TIMEOUT_S)
            print(f"  exit {done.returncode} in {time.monotonic() - start:.1f} s", flush=True)
            if done.returncode not in expected:
                failures.append((" ".join(words), done.returncode, done.stdout[-3000:]))
        for words, expected, process, log in background:  # a block that forgot its `wait`
            process.kill()
            failures.append((" ".join(words), "left running (no wait)", log.read_text()[-3000:]))
    for words, rc, output in failures:
        print(f"FAILED ({rc}): {words}\n{output}", file=sys.stderr)
    print(f"{args.page}: {ran} commands, {len(failures)} failed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
