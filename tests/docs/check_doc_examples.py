#!/usr/bin/python3
"""Runs the documented commands of docs/*.md and compares what they print with the page.

An example is a fenced ```sh block followed, with only blank lines between, by a marker comment and a fenced
output block:

    ```sh
    build/graspbench scene validate scenes/default.yaml
    ```

    <!-- output: checked by tests/docs -->
    ```
    scenes/default.yaml: valid
    ```

The commands of the sh block run as one /bin/sh -e script in a scratch folder that holds copies of the
repository's scenes/, assets/, tests/, tools/ and scripts/, so relative paths resolve as they do from the
repository root and nothing is written into the tree. `build/graspbench` stands for the program under test
(`build/tools/make_objects` for the object generator, when given), and an absolute `/tmp/...` path for a folder
of the scratch folder; in what the commands print, both are written back as the page shows them. The blocks of
one page run in page order in one scratch folder, so a later block may use what an earlier one wrote. They run
with OMP_WAIT_POLICY=PASSIVE (as make runs the program) and without ROS_PACKAGE_PATH and DISPLAY, which a page
sets where it needs them. docs/results/ is a record of measurements and is not run.

Matching, line by line after trailing spaces are dropped: `…` inside a line matches any text on that line (a
time, a hash), and a line holding only `…` matches any number of lines, none included (progress lines, the
start of a long output). Everything else must be equal.

Options, after the marker's text and separated by semicolons, e.g.
`<!-- output: checked by tests/docs; exit 2; stderr -->`:

    exit N          the script's expected exit status (default 0)
    stdout          compare what the script writes to stdout (the default)
    stderr          compare its stderr
    both            compare stdout and stderr together, through one pipe, as `2>&1` shows them
    timeout S       seconds the block may take (default 120)
    needs dsgd      skip the block when the program was built without libtorch
    needs python3-opencv  skip it when Debian's /usr/bin/python3 cannot import cv2 and numpy

`<!-- file: PATH -->` before a fenced block writes that block, as the page shows it, to PATH in the page's
scratch folder before the page's examples run (a mesh or a YAML file that an example then loads).

A command whose output cannot be checked here (it needs minutes, a fuzzing build, a cluster) is followed by
`<!-- output: not checked (REASON) -->` instead; an sh block followed directly by an unmarked output block is an
error, so a new example is either checked or says why not.

The pages a page names (`docs/X.md`, `results/Y.md`) must exist, so a link cannot outlive a page either.

Usage: check_doc_examples.py PROGRAM SOURCE_DIR [--make-objects PATH] [--page NAME]... [--show] [--jobs N]
Exit status 0 when every checked example matches, 1 otherwise, 2 for a malformed page or bad arguments.
"""

import argparse
import concurrent.futures
import difflib
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

CHECKED = re.compile(r"^<!--\s*output:\s*checked by tests/docs\s*(?:;(?P<options>.*?))?\s*-->$")
NOT_CHECKED = re.compile(r"^<!--\s*output:\s*not checked \((?P<reason>.+)\)\s*-->$")
FILE = re.compile(r"^<!--\s*file:\s*(?P<path>\S+)\s*-->$")
FENCE = re.compile(r"^(?P<indent> {0,3})(?P<fence>```+|~~~+)(?P<info>.*)$")  # 4 spaces: an indented code block
ELLIPSIS = "\u2026"
COPIED = ("scenes", "assets", "tests", "tools", "scripts")
DEFAULT_TIMEOUT_S = 120


class PageError(Exception):
    """A page whose markers do not fit the rules above."""


class Block:
    def __init__(self, info, text, first_line, last_line):
        self.info, self.text, self.first_line, self.last_line = info, text, first_line, last_line


class Example:
    def __init__(self, page, line, script, expected, options):
        self.page, self.line, self.script, self.expected = page, line, script, expected
        self.exit_code, self.stream, self.timeout_s, self.needs = 0, "stdout", DEFAULT_TIMEOUT_S, []
        for option in filter(None, (o.strip() for o in options.split(";"))):
            words = option.split()
            if words[0] == "exit" and len(words) == 2 and words[1].isdigit():
                self.exit_code = int(words[1])
            elif words[0] in ("stdout", "stderr", "both") and len(words) == 1:
                self.stream = words[0]
            elif words[0] == "timeout" and len(words) == 2 and words[1].isdigit():
                self.timeout_s = int(words[1])
            elif words[0] == "needs" and len(words) == 2 and words[1] in ("dsgd", "python3-opencv"):
                self.needs.append(words[1])
            else:
                raise PageError(f"{page}:{line}: unknown option '{option}' in the output marker")


def read_blocks(lines):
    """Fenced blocks and the other lines, in order: (kind, value, line number) with kind 'block' or 'line'."""
    items, i = [], 0
    while i < len(lines):
        m = FENCE.match(lines[i])
        if not m:
            items.append(("line", lines[i].rstrip(), i + 1))
            i += 1
            continue
        indent, fence, info = m.group("indent"), m.group("fence"), m.group("info").strip()
        closing = re.compile(r"^ {0,3}" + re.escape(fence[0]) + "{" + str(len(fence)) + r",}\s*$")
        body, j = [], i + 1
        while j < len(lines) and not closing.match(lines[j]):
            body.append(lines[j][len(indent):] if lines[j].startswith(indent) else lines[j].lstrip())
            j += 1
        if j == len(lines):
            raise PageError(f"line {i + 1}: fence not closed")
        items.append(("block", Block(info, "".join(l + "\n" for l in body), i + 1, j + 1), i + 1))
        i = j + 1
    return items


def parse_page(path, name):
    """The page's examples and the files it asks to be written: ([Example], {path: text})."""
    with open(path, encoding="utf-8") as f:
        lines = f.read().split("\n")
    try:
        items = read_blocks(lines)
    except PageError as e:
        raise PageError(f"{name}:{e}") from None
    examples, files = [], {}

    def next_significant(k):
        while k < len(items) and items[k][0] == "line" and items[k][1].strip() == "":
            k += 1
        return k

    for k, (kind, value, number) in enumerate(items):
        if kind == "line" and (CHECKED.match(value) or NOT_CHECKED.match(value)):
            before = k - 1
            while before >= 0 and items[before][0] == "line" and items[before][1].strip() == "":
                before -= 1
            after = next_significant(k + 1)
            if before < 0 or items[before][0] != "block" or items[before][1].info != "sh":
                raise PageError(f"{name}:{number}: an output marker must follow a ```sh block")
            if after == len(items) or items[after][0] != "block":
                raise PageError(f"{name}:{number}: an output marker must be followed by a fenced output block")
            m = CHECKED.match(value)
            if m:
                examples.append(
                    Example(name, items[after][1].first_line, items[before][1].text, items[after][1].text,
                            m.group("options") or ""))
        elif kind == "line" and FILE.match(value):
            after = next_significant(k + 1)
            if after == len(items) or items[after][0] != "block":
                raise PageError(f"{name}:{number}: a file marker must be followed by a fenced block")
            files[FILE.match(value).group("path")] = items[after][1].text
        elif kind == "block" and value.info == "sh":
            after = next_significant(k + 1)
            if after < len(items) and items[after][0] == "block" and items[after][1].info in ("", "text"):
                raise PageError(f"{name}:{items[after][1].first_line}: output after a ```sh block needs a marker: "
                                "<!-- output: checked by tests/docs --> or <!-- output: not checked (why) -->")
    return examples, files


def missing_pages(docs):
    """Pages named in docs/*.md and docs/results/*.md (`docs/X.md`, `results/Y.md`) that do not exist."""
    named = re.compile(r"(?<![\w/.-])(?:docs/)?((?:results/)?[\w.-]+\.md)\b")
    missing = []
    for folder in (docs, os.path.join(docs, "results")):
        for page in sorted(p for p in os.listdir(folder) if p.endswith(".md")):
            with open(os.path.join(folder, page), encoding="utf-8") as f:
                text = f.read()
            for m in named.finditer(text):
                target = m.group(1)
                if ("/" in target or m.group(0).startswith("docs/")) and not os.path.exists(os.path.join(docs, target)):
                    line = text.count("\n", 0, m.start()) + 1
                    missing.append(f"{os.path.relpath(os.path.join(folder, page), os.path.dirname(docs))}:{line}: "
                                   f"no page {m.group(0)}")
    return missing


def pattern_of(expected):
    """A regular expression for the expected block: `…` in a line is any text, a line of `…` any lines."""
    parts = []
    for line in expected.rstrip("\n").split("\n"):
        line = line.rstrip()
        if line == ELLIPSIS:
            parts.append(r"(?:[^\n]*\n)*?")
        else:
            parts.append(r"[^\n]*?".join(re.escape(piece) for piece in line.split(ELLIPSIS)) + r"\n")
    return re.compile("".join(parts))


def resolved(expected, actual):
    """The expected lines with each wildcard line that matches an actual line replaced by it, for the diff."""
    unused, lines = actual.splitlines(), []
    for line in expected.splitlines():
        match = None
        if ELLIPSIS in line and line != ELLIPSIS:
            single = pattern_of(line + "\n")
            match = next((a for a in unused if single.fullmatch(a + "\n")), None)
        if match is not None:
            unused.remove(match)
        lines.append(match if match is not None else line)
    return lines


def normalised(text):
    lines = [line.rstrip() for line in text.replace("\r\n", "\n").split("\n")]
    while lines and lines[-1] == "":
        lines.pop()
    return "".join(line + "\n" for line in lines)


class Runner:
    def __init__(self, program, source, make_objects):
        self.program, self.source = os.path.abspath(program), os.path.abspath(source)
        self.make_objects = os.path.abspath(make_objects) if make_objects else None
        self.show = False
        help_text = subprocess.run([self.program, "--help"], capture_output=True, text=True).stdout
        self.available = {"dsgd": re.search(r"^\s+model\s", help_text, re.M) is not None,
                          "python3-opencv": subprocess.run(["/usr/bin/python3", "-c", "import cv2, numpy"],
                                                           capture_output=True).returncode == 0}

    def scratch_for(self, files):
        scratch = os.path.realpath(tempfile.mkdtemp(prefix="graspbench-docs-"))
        for folder in COPIED:
            shutil.copytree(os.path.join(self.source, folder), os.path.join(scratch, folder), symlinks=True)
        os.mkdir(os.path.join(scratch, "tmp"))
        for path, text in files.items():
            target = os.path.join(scratch, path)
            os.makedirs(os.path.dirname(target), exist_ok=True)
            with open(target, "w", encoding="utf-8") as f:
                f.write(text)
        return scratch

    def script_for(self, example, scratch):
        """The block's commands as they run here, or None with the reason when a program is missing."""
        script = example.script
        if "build/tools/make_objects" in script:
            if not self.make_objects or not os.path.exists(self.make_objects):
                return None, "build/tools/make_objects not given"
            script = script.replace("build/tools/make_objects", shlex_quote(self.make_objects))
        script = script.replace("build/graspbench", shlex_quote(self.program))
        return re.sub(r"(?<![\w./-])/tmp/", scratch + "/tmp/", script), None

    def printed(self, text, scratch):
        """What a command printed, with the scratch folder and the programs as the page writes them."""
        text = text.replace(scratch + "/tmp/", "/tmp/").replace(scratch + "/", "").replace(scratch, ".")
        if self.make_objects:
            text = text.replace(self.make_objects, "build/tools/make_objects")
        return text.replace(self.program, "build/graspbench")

    def run(self, example, scratch):
        """(status, report): status 'ok', 'skipped' or 'failed'; report says what happened."""
        missing = [n for n in example.needs if not self.available[n]]
        if missing:
            return "skipped", f"needs {', '.join(missing)}"
        script, why_not = self.script_for(example, scratch)
        if script is None:
            return "skipped", why_not
        env = dict(os.environ, OMP_WAIT_POLICY="PASSIVE", PWD=scratch)
        env.pop("ROS_PACKAGE_PATH", None)
        env.pop("DISPLAY", None)
        started = time.monotonic()
        try:
            done = subprocess.run(["/bin/sh", "-e", "-c", script], cwd=scratch, env=env, stdin=subprocess.DEVNULL,
                                  stdout=subprocess.PIPE,
                                  stderr=subprocess.STDOUT if example.stream == "both" else subprocess.PIPE,
                                  timeout=example.timeout_s)
        except subprocess.TimeoutExpired:
            return "failed", f"timed out after {example.timeout_s} s"
        seconds = time.monotonic() - started
        out = done.stdout.decode("utf-8", "replace")
        err = done.stderr.decode("utf-8", "replace") if done.stderr is not None else ""
        actual = normalised(self.printed(err if example.stream == "stderr" else out, scratch))
        problems = []
        if done.returncode != example.exit_code:
            problems.append(f"exit status {done.returncode}, expected {example.exit_code}")
        if not pattern_of(normalised(example.expected)).fullmatch(actual):
            diff = difflib.unified_diff(resolved(normalised(example.expected), actual), actual.splitlines(),
                                        "the page", "the command", lineterm="")
            problems.append("output differs:\n" + "\n".join(diff))
        if problems and example.stream != "stderr" and err:
            problems.append("its stderr:\n" + self.printed(err, scratch).rstrip())
        if problems:
            return "failed", "\n".join(problems) + "\nit printed:\n" + actual
        return "ok", f"{seconds:.1f} s" + ("\n" + actual if self.show else "")


def shlex_quote(path):
    return "'" + path.replace("'", "'\\''") + "'"


def check_page(runner, page, examples, files, keep):
    scratch = runner.scratch_for(files)
    results = []
    try:
        for example in examples:
            results.append((example, *runner.run(example, scratch)))
    finally:
        if keep:
            print(f"{page}: scratch folder kept: {scratch}", flush=True)
        else:
            shutil.rmtree(scratch, ignore_errors=True)
    return results


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("program", help="the built graspbench program")
    parser.add_argument("source", help="the repository root (docs/ and the assets the commands use)")
    parser.add_argument("--make-objects", help="the built make_objects program, for docs/objects.md")
    parser.add_argument("--page", action="append", default=[], help="check only this page (e.g. trials.md)")
    parser.add_argument("--show", action="store_true", help="print what every example printed")
    parser.add_argument("--keep", action="store_true", help="keep the scratch folders")
    parser.add_argument("--jobs", type=int, default=2, help="pages checked at a time (default 2)")
    args = parser.parse_args()
    docs = os.path.join(args.source, "docs")
    if not os.path.isfile(args.program) or not os.path.isdir(docs):
        print(f"check_doc_examples: need the program and the repository root, got {args.program} {args.source}",
              file=sys.stderr)
        return 2
    pages = sorted(p for p in os.listdir(docs) if p.endswith(".md"))
    unknown = [p for p in args.page if p not in pages]
    if unknown:
        print(f"check_doc_examples: no page {', '.join(unknown)} in {docs}", file=sys.stderr)
        return 2
    parsed = {}
    try:
        for page in args.page or pages:
            parsed[page] = parse_page(os.path.join(docs, page), "docs/" + page)
    except PageError as e:
        print(f"check_doc_examples: {e}", file=sys.stderr)
        return 2
    missing = missing_pages(docs)
    if missing:
        print("check_doc_examples: " + "\n".join(missing), file=sys.stderr)
        return 2
    runner = Runner(args.program, args.source, args.make_objects)
    runner.show = args.show
    started = time.monotonic()
    with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, args.jobs)) as pool:
        futures = {page: pool.submit(check_page, runner, page, examples, files, args.keep)
                   for page, (examples, files) in parsed.items() if examples}
        counts = {"ok": 0, "skipped": 0, "failed": 0}
        for page, future in futures.items():
            for example, status, report in future.result():
                counts[status] += 1
                print(f"{example.page}:{example.line}: {status}: {report}", flush=True)
    print(f"doc examples: {counts['ok']} matched, {counts['failed']} failed, {counts['skipped']} skipped "
          f"in {time.monotonic() - started:.0f} s")
    return 1 if counts["failed"] else 0


if __name__ == "__main__":
    sys.exit(main())
