"""What systemd makes of swarmproof's unit and environment files, as far as
the tests need it (package_test checks the units' command lines; the deploy
rehearsal's systemctl stand-in runs them): KEY=VALUE environment files, and
ExecStart with ${X} as one word and $X split at whitespace."""
import re
import shlex


def env_file(path):
    """KEY=VALUE lines as systemd reads them (quotes removed)."""
    values = {}
    with open(path) as f:
        for line in f:
            line = line.strip()
            if not line or line.startswith("#"):
                continue
            key, _, value = line.partition("=")
            values[key] = " ".join(shlex.split(value))
    return values


def directives(unit_path, instance=""):
    """[(key, value)] of every Key=Value line, %i replaced by `instance`."""
    out = []
    with open(unit_path) as f:
        for line in f:
            line = line.strip()
            if not line or line.startswith(("#", ";", "[")):
                continue
            key, _, value = line.partition("=")
            out.append((key, value.replace("%i", instance)))
    return out


def expand(command, env):
    """An ExecStart value as argv: ${X} is one word, $X splits."""
    argv = []
    for word in command.split():
        m = re.fullmatch(r"\$\{(\w+)\}|\$(\w+)", word)
        if m and m.group(1):
            argv.append(env[m.group(1)])
        elif m:
            argv += env.get(m.group(2), "").split()
        else:
            argv.append(word)
    return argv


def exec_start(unit_path, env, instance=""):
    command = next(v for k, v in directives(unit_path, instance) if k == "ExecStart")
    return expand(command, env)
