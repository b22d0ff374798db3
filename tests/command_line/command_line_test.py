"""Every odamot-* executable of the build speaks the one command-line style
(odamot::CommandLine): --help exits 0 and lists every option with its default
(or says it is required, repeatable or a flag); an unknown option, and an
option without its value, exit 2 with a message naming the option.

The tools are found in the build's bin folder, so a new one cannot escape;
and every odamot_add_app(odamot-...) of the source tree must be there, so an
empty or stale bin folder fails instead of passing. The Google Benchmark apps
keep Google Benchmark's flags: their --help exits 0 and an unknown flag exits 2.

    command_line_test.py SOURCE_DIR BIN_DIR
"""
import pathlib
import re
import subprocess
import sys

source_dir, bin_dir = pathlib.Path(sys.argv[1]), pathlib.Path(sys.argv[2])
failures = []


def fail(tool, what, result=None):
    detail = ""
    if result is not None:
        detail = f"\n  exit {result.returncode}\n  stdout: {result.stdout[:2000]}\n  stderr: {result.stderr[:2000]}"
    failures.append(f"{tool}: {what}{detail}")


def run(tool, *args):
    # No display and a throw-away LCM URL: a tool that wrongly ignored its
    # arguments and started would not reach anything; the timeout ends it.
    env = {"PATH": "/usr/bin:/bin", "LCM_DEFAULT_URL": "udpm://239.255.76.99:7699?ttl=0"}
    try:
        return subprocess.run([str(bin_dir / tool), *args], capture_output=True, text=True, timeout=60, env=env)
    except subprocess.TimeoutExpired as e:
        text = lambda b: b.decode(errors="replace") if isinstance(b, bytes) else (b or "")
        return subprocess.CompletedProcess(e.cmd, 124, text(e.stdout), "timed out after 60 s: " + text(e.stderr))


def entries(help_text):
    """The option entries of a --help text: {"--name": (value_name, text)}, continuation lines joined."""
    found, current = {}, None
    for line in help_text.splitlines():
        m = re.match(r"^  (--[a-z0-9][a-z0-9-]*)(?:, -h)?(?: (\S+))?(?:\s{2,}(.*))?$", line)
        if m:
            current = m.group(1)
            found[current] = [m.group(2) or "", m.group(3) or ""]
        elif current and line.startswith(" " * 24) and line.strip():
            found[current][1] += " " + line.strip()
        else:
            current = None
    return {k: (v[0], v[1]) for k, v in found.items()}


declared = set()
for cmake in list(source_dir.glob("apps/*/CMakeLists.txt")) + list(source_dir.glob("tests/*/CMakeLists.txt")):
    declared |= set(re.findall(r"odamot_add_app\((odamot-[a-z0-9-]+)[\s)]", cmake.read_text()))
tools = sorted(p.name for p in bin_dir.glob("odamot-*") if p.is_file() and p.stat().st_mode & 0o111)
for missing in sorted(declared - set(tools)):
    fail(missing, f"declared in the source tree but not in {bin_dir} (build everything first)")

checked = []
for tool in tools:
    helped = run(tool, "--help")
    if helped.returncode != 0:
        fail(tool, "--help did not exit 0", helped)
        continue
    unknown = run(tool, "--no-such-option-xyz")
    if "--benchmark_filter" in helped.stdout:  # Google Benchmark's own flags (issue 14: they keep them)
        if unknown.returncode != 2 or "--no-such-option-xyz" not in unknown.stdout + unknown.stderr:
            fail(tool, "Google Benchmark app: an unknown flag did not exit 2 naming it", unknown)
        checked.append(f"{tool} (Google Benchmark flags)")
        continue
    if not helped.stdout.startswith(f"usage: {tool}"):
        fail(tool, "--help does not start with 'usage: <tool>'", helped)
    options = entries(helped.stdout)
    if "--help" not in options:
        fail(tool, "--help does not list --help, -h", helped)
    for name, (value_name, text) in options.items():
        if name == "--help":
            continue
        if value_name and not re.search(r"\((default: [^)]|required\)|repeatable; default: none\))", text):
            fail(tool, f"{name} {value_name}: its help gives no default: '{text}'")
        if not value_name and "default" in text:
            fail(tool, f"flag {name} shows a default: '{text}'")
    if unknown.returncode != 2 or "unknown option '--no-such-option-xyz'" not in unknown.stderr:
        fail(tool, "an unknown option did not exit 2 naming it on stderr", unknown)
    with_value = [name for name, (value_name, _) in options.items() if value_name]
    for name in with_value[-1:]:  # an option as the last word has no value
        missing = run(tool, name)
        if missing.returncode != 2 or f"{name} needs a value" not in missing.stderr:
            fail(tool, f"'{tool} {name}' (no value) did not exit 2 naming {name}", missing)
    checked.append(f"{tool} ({len(options) - 1} options)")

print("checked:", ", ".join(checked))
if not tools:
    fail(str(bin_dir), "no odamot-* executables")
if failures:
    print("\n".join(failures), file=sys.stderr)
    sys.exit(1)
print(f"{len(tools)} tools speak the one command-line style")
