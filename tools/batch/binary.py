"""What a rendertool binary is and what it accepts, read from `--version`, `--help` and `--list-devices`.

The batch runner asks once per run, so that a matrix written for options that have not landed yet (ray
sorting's `--sort ...`) still runs today: cells that need an option or a value the binary lacks are
skipped with one warning per missing option, and run as soon as a binary that has it is given.
"""
import re
import subprocess

# An option line of CLI11's help: "  --bvh TEXT:{karras,ploc}=karras" or "  -o,--output TEXT=out.exr".
_OPTION_LINE = re.compile(r"^\s+(?:-\w,)?(--[a-z][a-z0-9-]*)\b(.*)$")
_CHOICES = re.compile(r":\{([^}]*)\}")
_RANGE = re.compile(r"\bin \[\s*([-+0-9.eE]+)\s*-\s*([-+0-9.eE]+)\s*\]")
_COMMIT = re.compile(r"\(commit ([^)\s]+)\)")
_DEVICE_LINE = re.compile(r"^(\d+): (.*?)(?: \((CPU|discrete GPU|integrated GPU|virtual GPU|other)\))?$")


class OptionSpec:
    """One option of --help: the values CLI11 prints as allowed, when it prints any."""

    def __init__(self, flag, choices=None, low=None, high=None):
        self.flag = flag
        self.choices = choices  # a set of strings, or None when any text goes
        self.low, self.high = low, high  # a numeric range, or None

    def refuses(self, value):
        """Why the binary would refuse VALUE for this option, or None when it accepts it."""
        text = str(value)
        if self.choices is not None and text not in self.choices:
            return f"{self.flag} {text} is not one of {','.join(sorted(self.choices))}"
        if self.low is not None:
            try:
                number = float(text)
            except ValueError:
                return f"{self.flag} {text} is not a number"
            if not self.low <= number <= self.high:
                return f"{self.flag} {text} is outside [{self.low:g}, {self.high:g}]"
        return None


def parse_help(text):
    """{flag: OptionSpec} of every long option in CLI11's --help text."""
    options = {}
    for line in text.splitlines():
        match = _OPTION_LINE.match(line)
        if not match:
            continue
        flag, rest = match.groups()
        choices = _CHOICES.search(rest)
        bounds = _RANGE.search(rest)
        options[flag] = OptionSpec(flag,
                                   choices=set(c.strip() for c in choices.group(1).split(",")) if choices else None,
                                   low=float(bounds.group(1)) if bounds else None,
                                   high=float(bounds.group(2)) if bounds else None)
    return options


def parse_commit(version_text):
    match = _COMMIT.search(version_text)
    return match.group(1) if match else "unknown"


def parse_devices(text):
    """[(index, name, type)] of `rendertool --list-devices`."""
    devices = []
    for line in text.splitlines():
        match = _DEVICE_LINE.match(line)
        if match:
            devices.append((int(match.group(1)), match.group(2), match.group(3) or "unknown"))
    return devices


def _output(path, *args, timeout=120):
    result = subprocess.run([str(path), *args], capture_output=True, text=True, timeout=timeout)
    if result.returncode != 0:
        tail = (result.stderr or result.stdout).strip().splitlines()[-1:] or ["no output"]
        raise RuntimeError(f"{path} {' '.join(args)} failed with exit status {result.returncode}: {tail[0]}")
    return result.stdout


class Binary:
    """A rendertool binary's commit and options, asked once."""

    def __init__(self, path):
        self.path = str(path)
        self.version = _output(path, "--version").strip()
        self.commit = parse_commit(self.version)
        self.options = parse_help(_output(path, "--help"))

    def devices(self):
        return parse_devices(_output(self.path, "--list-devices"))

    def refuses(self, flag, value):
        """Why this binary cannot run FLAG VALUE (unknown option or refused value), or None."""
        spec = self.options.get(flag)
        if spec is None:
            return f"this rendertool (commit {self.commit}) has no {flag} option"
        return None if value is None else spec.refuses(value)
