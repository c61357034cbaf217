#!/usr/bin/env python3
"""Measures the firmware: flash and RAM of the release builds, peak stack,
instructions per internal step (QEMU -icount shift=0, SysTick), for the
Cortex-M4F (mps2-an386) and the Cortex-M7 with FPv5-D16 (mps2-an500).

    python3 embedded/measure.py          # the table, with every command
    python3 embedded/measure.py --json   # one JSON object (below), nothing else on stdout
    python3 embedded/measure.py --rotor rotors/overhung.toml   # another rotor
    python3 embedded/measure.py --image model.img              # a model image
    python3 embedded/measure.py --rotor FILE --m7-opt-level s  # the M7 build at another opt-level

Without --rotor or --image: the core's paper rotor. With --rotor FILE the
harness writes the rotor's model image at its own sizes (`cargo run
--release --bin rotorbed -- rotor FILE --image embedded/target/images/<name>.img`,
from the repository's root) and the firmware is built with
ROTORBED_IMAGE set to it (embedded/build.rs): with the feature `compact`
(the paper rotor's list capacities) if the rotor fits them, else, as
build.rs then asks, with `--no-default-features` (the core's full
capacities). An image of the paper rotor builds the paper rotor's
firmware. Another rotor's runs are from its static equilibrium:
`startup_3000`, `startup_8000` (constant speed) and `startup_ramp_3000`
(3000 -> 3100 rpm).

Prints every figure of docs/embedded.md with the command that gives it.
Needs qemu-system-arm and, for the section sizes, arm-none-eabi-size
(apt: binutils-arm-none-eabi) or llvm-size.

The JSON object: instructions per internal step of the runs from the
settled motion (`steady_8000`: 8000 rpm, disc clear of the casing;
`rubbing_3000`: 3000 rpm, rubbing all round; `ramp`: 8000 -> 8100 rpm over
the run) and of the runs from the static equilibrium (`startup_3000` ...),
per core; the RAM each core needs (static data + peak stack, bytes), the
flash (vector table + text + rodata + data, bytes), the RAM budget of
memory.x, and the internal step h (s):

    {"m7": {"steady_8000": ..., "rubbing_3000": ..., "ramp": ..., ...},
     "m4f": {...}, "ram_bytes": {"m4f": ..., "m7": ...},
     "flash_bytes": {"m4f": ..., "m7": ...}, "ram_budget_bytes": ...,
     "stack_bytes": {...}, "simulator_bytes": ..., "time_step_s": ...,
     "rotor": name, "sizes": {"H": ..., "N": ..., "NL": ...} (an image's),
     "capacities": "compact" or "full",
     "monitor": {"m7": {"steady_8000": {"step": ..., "step_alone": ..., "cost": ...,
                                        "worst_step": ..., "worst_step_without_revolution": ...,
                                        "telemetry_piece": ...}, "rubbing_3000": ..., "ramp": ...},
                 "m4f": {...}, "monitor_bytes": ...}}

`monitor`: the indicators' cost. Instructions per internal step of the
monitored runs (`Simulator::step_monitored`, window 8 revolutions) against
the same run's steps alone (`step_alone`, the unmonitored run of the key),
and their difference (`cost`, the monitor's own); the worst tick of the
run (after the first: the step and the telemetry computed in that tick,
the step in which a revolution completes and the monitor closes it), the
worst tick in which none completes (its telemetry piece included), and the
worst telemetry piece alone (the window's indicators, or one probe's
printed ones: one a tick after a revolution), each timed on its own
(resolution 40 instructions, one `ticks()` read included); `monitor_bytes`:
size_of::<Monitor>() (in RAM, counted in `ram_bytes`).
"""
import json
import os
import re
import shutil
import struct
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
M7_FLAGS = '["-C","target-cpu=cortex-m7","-C","target-feature=+fp-armv8d16"]'
# (key, name, QEMU machine, cpu, cargo profile, target dir, extra cargo arguments)
VARIANTS = [
    ("m4f", "Cortex-M4F", "mps2-an386", "cortex-m4", "release", "target", []),
    ("m7", "Cortex-M7 FPv5-D16", "mps2-an500", "cortex-m7", "m7", "target/m7",
     ["--config", f"target.thumbv7em-none-eabihf.rustflags={M7_FLAGS}"]),
]
QEMU = ["-nographic", "-monitor", "none", "-serial", "none",
        "-semihosting-config", "enable=on,target=native",
        "-icount", "shift=0,align=off,sleep=off", "-kernel"]
# JSON key of each firmware run.
RUN_KEYS = {"steady8000": "steady_8000", "rubbing3000": "rubbing_3000", "ramp8000": "ramp",
            "const3000": "startup_3000", "const4500": "startup_4500", "const8000": "startup_8000",
            "ramp3000": "startup_ramp_3000"}
# JSON key of each monitored run (the firmware's `mrun`), and the run it is
# the monitored twin of.
MON_KEYS = {"msteady8000": "steady_8000", "mrubbing3000": "rubbing_3000", "mramp8000": "ramp",
            "mconst3000": "startup_3000", "mconst8000": "startup_8000", "mramp3000": "startup_ramp_3000"}


def write_image(rotor, say):
    """The model image of rotor file `rotor`, written by the harness."""
    root = os.path.dirname(HERE)
    name = os.path.splitext(os.path.basename(rotor))[0]
    out = os.path.join(HERE, "target", "images", name + ".img")
    os.makedirs(os.path.dirname(out), exist_ok=True)
    cmd = ["cargo", "run", "--release", "--bin", "rotorbed", "--", "rotor", os.path.abspath(rotor), "--image", out]
    say("  $ " + " ".join(cmd))
    p = subprocess.run(cmd, cwd=root, capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"writing the model image of {rotor} failed:\n{p.stderr[-2000:]}")
    return out


def build_firmware(build, image, say):
    """Builds the firmware (`build` the cargo command) for `image` (None: the
    paper rotor); the capacities it was built with."""
    env = dict(os.environ)
    env.pop("ROTORBED_IMAGE", None)
    if image:
        env["ROTORBED_IMAGE"] = image
    p = subprocess.run(build, cwd=HERE, env=env, capture_output=True, text=True)
    if p.returncode != 0 and image and "--no-default-features" in p.stderr:
        # build.rs: the rotor needs more than the compact capacities.
        say("  (the rotor does not fit the compact capacities: with --no-default-features)")
        say("  $ " + " ".join(["cd", "embedded", "&&", "ROTORBED_IMAGE=" + image]
                              + [a if '"' not in a else f"'{a}'" for a in build] + ["--no-default-features"]))
        p = subprocess.run(build + ["--no-default-features"], cwd=HERE, env=env, capture_output=True, text=True)
        if p.returncode == 0:
            return "full"
    if p.returncode != 0:
        errors = [l for l in p.stderr.splitlines() if "error" in l]
        sys.exit("building the firmware failed:\n" + "\n".join(errors[-20:]))
    return "compact"


def measure(say, image=None, m7_opt=None):
    size_tool = shutil.which("arm-none-eabi-size") or shutil.which("llvm-size")
    with open(os.path.join(HERE, "memory.x")) as f:
        ram_budget = int(re.search(r"RAM\s*:.*LENGTH\s*=\s*(\d+)K", f.read()).group(1)) * 1024
    result = {"ram_bytes": {}, "flash_bytes": {}, "stack_bytes": {}, "ram_budget_bytes": ram_budget,
              "monitor": {}}
    for key, name, machine, cpu, profile, tdir, extra in VARIANTS:
        say(f"== {name} on QEMU {machine}")
        build = ["cargo", "build", "--profile", profile, "--target-dir", tdir] + extra
        if key == "m7" and m7_opt:
            # (A rotor whose M7 firmware at opt-level 2 outgrows the flash.)
            level = m7_opt if m7_opt.isdigit() else f'"{m7_opt}"'
            build += ["--config", f"profile.m7.opt-level={level}"]
        prefix = ["ROTORBED_IMAGE=" + image] if image else []
        say("  $ " + " ".join(["cd", "embedded", "&&"] + prefix + [a if '"' not in a else f"'{a}'" for a in build]))
        result["capacities"] = build_firmware(build, image, say)
        elf = os.path.join(tdir, "thumbv7em-none-eabihf", profile, "rotorbed-embedded")
        sec = {}
        if size_tool:
            say(f"  $ {os.path.basename(size_tool)} -A {elf}")
            out = subprocess.run([size_tool, "-A", elf], cwd=HERE, check=True,
                                 capture_output=True, text=True).stdout
            for line in out.splitlines():
                w = line.split()
                if len(w) >= 2 and w[0].startswith(".") and w[1].isdigit():
                    sec[w[0]] = int(w[1])
            flash = sum(sec.get(s, 0) for s in (".vector_table", ".text", ".rodata", ".data"))
            result["flash_bytes"][key] = flash
            say(f"  flash: .vector_table {sec.get('.vector_table', 0)} + .text {sec.get('.text', 0)}"
                f" + .rodata {sec.get('.rodata', 0)} + .data {sec.get('.data', 0)} = {flash} B"
                f" ({flash / 1024:.1f} KiB)")
            say(f"  static RAM: .data {sec.get('.data', 0)} + .bss {sec.get('.bss', 0)}"
                f" + .uninit {sec.get('.uninit', 0)} B")
        run = ["qemu-system-arm", "-machine", machine, "-cpu", cpu] + QEMU + [elf]
        say("  $ " + " ".join(run))
        p = subprocess.run(run, cwd=HERE, capture_output=True, text=True, timeout=1200)
        if p.returncode != 0:
            sys.exit(f"firmware failed with exit code {p.returncode}:\n{p.stdout[-2000:]}\n{p.stderr[-2000:]}")
        lines = [l.split() for l in p.stdout.splitlines() if not l.startswith(("o ", "state ", "start "))]
        get = {l[0]: l for l in lines if l}
        instr, ticks = int(get["calibrate"][1]), int(get["calibrate"][2])
        per_tick = round(instr / ticks)
        say(f"  calibration: {instr} instructions in {ticks} SysTick ticks -> {per_tick} instructions a tick")
        stack = int(get["stack"][1])
        static_ram = sec.get(".data", 0) + sec.get(".bss", 0) + sec.get(".uninit", 0)
        result["stack_bytes"][key] = stack
        result["ram_bytes"][key] = static_ram + stack
        sizes = {l[1]: int(l[2]) for l in lines if l[0] == "size"}
        result["simulator_bytes"] = sizes["simulator"]
        result["monitor"]["monitor_bytes"] = sizes["monitor"]
        say(f"  peak stack (printed + timed passes): {stack} B of {get['stack'][2]} B;"
            f" size_of::<Simulator>() = {sizes['simulator']} B, size_of::<Monitor>() = {sizes['monitor']} B; stack on entry to main {get['main'][2]} B")
        say(f"  RAM: static {static_ram} B + peak stack {stack} B = {static_ram + stack} B"
            f" ({(static_ram + stack) / 1024:.1f} KiB) of {ram_budget} B")
        steps, per_run, monitored = {}, {}, {}
        for l in lines:
            if l[0] == "h":
                result["time_step_s"] = struct.unpack("<d", int(l[1], 16).to_bytes(8, "little"))[0]
            if l[0] == "run":
                steps[l[1]] = int(l[3])
            if l[0] == "mrun":
                steps[l[1]] = int(l[4])
            if l[0] == "rotor":
                result["rotor"] = l[1]
                result["sizes"] = {"H": int(l[2]), "N": int(l[3]), "NL": int(l[4])}
            if l[0] == "stackphase":
                say(f"  stack {l[1]}: building {l[2]} B, first step {l[3]} B, other steps {l[4]} B")
        for l in lines:
            if l[0] == "ticks":
                new, first, rest = (int(x) * per_tick for x in l[2:5])
                n = steps[l[1]]
                per_step = rest / (n - 1)
                if l[1] in MON_KEYS:
                    monitored.setdefault(MON_KEYS[l[1]], {})["step"] = round(per_step)
                else:
                    per_run[RUN_KEYS.get(l[1], l[1])] = round(per_step)
                say(f"  instructions {l[1]}: building {new}, first step {first},"
                    f" each of the other {n - 1} steps {per_step:.1f}")
            if l[0] == "worst":
                worst, k, plain, ind = int(l[2]) * per_tick, int(l[3]), int(l[4]) * per_tick, int(l[5]) * per_tick
                monitored.setdefault(MON_KEYS[l[1]], {}).update(
                    {"worst_step": worst, "worst_step_without_revolution": plain, "telemetry_piece": ind})
                say(f"  monitored {l[1]}: worst tick {worst} (step {k}), worst without a revolution {plain},"
                    f" worst telemetry piece {ind}")
        for run, m in monitored.items():
            m["step_alone"] = per_run.get(run)
            m["cost"] = m["step"] - m["step_alone"]
            say(f"  monitor {run}: {m['step']} instructions a step against {m['step_alone']} alone"
                f" (+{m['step'] - m['step_alone']})")
        result[key] = per_run
        result["monitor"][key] = monitored
    return result


def main():
    args = sys.argv[1:]
    quiet = "--json" in args
    say = (lambda _: None) if quiet else print
    image = None
    for flag in ("--rotor", "--image"):
        if flag in args:
            i = args.index(flag)
            if i + 1 >= len(args):
                sys.exit(f"{flag} needs a file")
            image = args[i + 1] if flag == "--image" else write_image(args[i + 1], say)
    m7_opt = None
    if "--m7-opt-level" in args:
        i = args.index("--m7-opt-level")
        if i + 1 >= len(args) or args[i + 1] not in ("0", "1", "2", "3", "s", "z"):
            sys.exit("--m7-opt-level needs 0, 1, 2, 3, s or z")
        m7_opt = args[i + 1]
    image = os.path.abspath(image) if image else None
    result = measure(say, image, m7_opt)
    if m7_opt:
        result["m7_opt_level"] = m7_opt
    result.setdefault("rotor", "paper")
    if quiet:
        print(json.dumps(result, indent=1))


if __name__ == "__main__":
    main()
