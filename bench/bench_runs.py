#!/usr/bin/python3
"""End-to-end benchmark of `revmesh run` and `revmesh replay`: prints Markdown tables.

Sections (--only, comma-separated; default all but `big` and `scaled`):
  ladder   the bar (`generate box --h H`) twisted 180 deg in 100 steps with the defaults,
           for H in --ladder-h: tets in -> out, user CPU, s/step, us/tet/step,
           attempts/tet, kept/rejected, peak bytes/tet, final worst energy, steps ending
           above d_max, exit code; and the cost exponent (least-squares slope of
           log CPU over log tets), beside that of the attempts (kept + rejected), over
           all the bars and without the smallest. With --repeat N each bar runs N
           times (median CPU).
  jobs     the thesis's two jobs (twist 180 deg / 360 steps at d_max 50; stretch 1.7x /
           300 steps at d_max 40) on the built-in bar and on a gmsh bar of ~4,000 tets.
  peer     one CGAL tetrahedral_isotropic_remeshing iteration on the same meshes
           (needs --peer, the bench_cgal_peer binary: scripts/bench_runs.sh builds it).
  idle     the fixed cost of a step with nothing to remesh (a 1° twist), per tet.
  replay   `revmesh replay` of the trace of the H=0.125 bar twisted 180 deg in 40 steps.
  big      the ~100k-tet bar (H = 1/18) twisted 180 deg in 360 steps.
  scaled   the ladder's bars with the twist scaled with H (180 deg x H / 0.25), so that
           the surface travels the same number of element widths on every bar: the cost
           of the same problem per element at every size; and the cost per tet of the
           H = 0.125 and 0.0625 bars against the twist in element widths.

Every figure is measured by this run (user CPU seconds and peak RSS from /usr/bin/time);
nothing is asserted. Meshes and outputs go under --data (never in git).
"""
import argparse
import csv
import json
import math
import os
import platform
import shutil
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def sh(cmd, **kw):
    return subprocess.run(cmd, check=True, capture_output=True, text=True, **kw)


def timed(cmd):
    """Runs cmd under /usr/bin/time; returns (exit code, user+sys CPU s, peak RSS bytes, wall s)."""
    fmt = "%U %S %M %e"
    p = subprocess.run(["/usr/bin/time", "-f", fmt, "-o", "/dev/stdout", "--quiet"] + cmd,
                       capture_output=True, text=True)
    last = p.stdout.strip().splitlines()[-1].split()
    user, system, rss_kb, wall = float(last[0]), float(last[1]), int(last[2]), float(last[3])
    return p.returncode, user + system, rss_kb * 1024, wall, p.stderr


def machine():
    model = ""
    try:
        for line in sh(["lscpu"]).stdout.splitlines():
            if line.startswith("Model name:"):
                model = line.split(":", 1)[1].strip()
    except Exception:
        pass
    try:
        commit = sh(["git", "-C", ROOT, "rev-parse", "--short", "HEAD"]).stdout.strip()
        dirty = sh(["git", "-C", ROOT, "status", "--porcelain", "--untracked-files=no"]).stdout
        commit += "+changes" if dirty.strip() else ""
    except Exception:
        commit = "?"
    load = os.getloadavg()
    return (f"{platform.node()}: {os.cpu_count()} cores, {model}; load average "
            f"{load[0]:.2f} at start; source {commit}")


class Bench:
    def __init__(self, args):
        self.revmesh = os.path.abspath(args.revmesh)
        self.peer = os.path.abspath(args.peer) if args.peer else None
        self.data = os.path.abspath(args.data)
        os.makedirs(self.data, exist_ok=True)

    def box(self, h):
        path = os.path.join(self.data, f"box_h{h}.vtu")
        if not os.path.exists(path):
            sh([self.revmesh, "generate", "box", "--h", str(h), "-o", path])
        return path

    def box_medit(self, h):
        path = os.path.join(self.data, f"box_h{h}.mesh")
        if not os.path.exists(path):
            sh([self.revmesh, "generate", "box", "--h", str(h), "-o", path])
        return path

    def gmsh_bar(self, ext="msh"):
        path = os.path.join(self.data, "gmsh_bar_0.16.msh")
        if not os.path.exists(path):
            geo = os.path.join(self.data, "bar.geo")
            with open(geo, "w") as f:
                f.write('SetFactory("OpenCASCADE");\nBox(1) = {0, 0, 0, 1, 1, 3};\n')
            sh(["gmsh", "-3", "-clmax", "0.16", geo, "-o", path + ".tmp.msh"])
            os.replace(path + ".tmp.msh", path)
        if ext == "mesh":
            medit = os.path.join(self.data, "gmsh_bar_0.16.mesh")
            if not os.path.exists(medit):
                sh(["gmsh", "-3", "-clmax", "0.16", os.path.join(self.data, "bar.geo"),
                    "-o", medit + ".tmp.mesh"])
                os.replace(medit + ".tmp.mesh", medit)
            return medit
        return path

    def run(self, name, mesh_args, extra=()):
        out = os.path.join(self.data, "runs", name)
        shutil.rmtree(out, ignore_errors=True)
        cmd = [self.revmesh, "run"] + list(mesh_args) + ["--frames", "none", "--quiet",
                                                        "--out", out] + list(extra)
        code, cpu, rss, wall, err = timed(cmd)
        with open(os.path.join(out, "summary.json")) as f:
            s = json.load(f)
        threshold = s["threshold"]
        above = 0
        worst_final = None
        with open(os.path.join(out, "stats.csv")) as f:
            for row in csv.DictReader(f):
                if row["phase"] != "remeshed":
                    continue
                worst = float(row["worst"])
                worst_final = worst
                if not worst <= threshold:
                    above += 1
        steps = s["deformation"]["steps"]
        tets_in = s["initial"]["elements"]
        kept = s["totals"]["ops_applied"]
        rejected = s["totals"]["ops_rejected"]
        return dict(cmd=" ".join(["revmesh"] + cmd[1:]), code=code, cpu=cpu, rss=rss,
                    wall=wall, tets_in=tets_in, tets_out=s["final"]["elements"], steps=steps,
                    kept=kept, rejected=rejected, worst=worst_final, above=above,
                    threshold=threshold, summary=s, err=err.strip().splitlines()[-1:] or [""])

    def peer_run(self, medit, h):
        p = subprocess.run(["/usr/bin/time", "-f", "%U %S %M", "-o", "/dev/stderr", "--quiet",
                            self.peer, medit, str(h)], capture_output=True, text=True, check=True)
        # (CGAL's reader chats on stdout; the peer's figures are its last line.)
        read_s, remesh_s, cells_in, cells_out = p.stdout.strip().splitlines()[-1].split()
        user, system, rss_kb = p.stderr.strip().splitlines()[-1].split()
        return dict(cpu=float(user) + float(system), remesh=float(remesh_s), read=float(read_s),
                    cells_in=int(cells_in), cells_out=int(cells_out))


def fmt_int(n):
    return f"{n:,}"


def row_of(r):
    st = r["steps"]
    return (f"{fmt_int(r['tets_in'])} → {fmt_int(r['tets_out'])} | {r['cpu']:.1f} | "
            f"{r['cpu'] / st:.3f} | {r['cpu'] / st / r['tets_in'] * 1e6:.2f} | "
            f"{(r['kept'] + r['rejected']) / r['tets_in']:.1f} | "
            f"{fmt_int(r['kept'])} / {fmt_int(r['rejected'])} | "
            f"{r['rss'] / r['tets_in']:.0f} | {r['worst']:.4g} | {r['above']} | {r['code']}")


HEAD = ("| tets in → out | CPU s | s / step | µs / tet / step | attempts / tet | kept / rejected "
        "| peak B / tet | final worst | steps above d_max | exit |")
RULE = "|---|---|---|---|---|---|---|---|---|---|"


def ladder(b, hs, repeat):
    print("\n## Ladder: the bar twisted 180° in 100 steps, defaults (d_max 45)\n")
    table(b, [(str(h), h, []) for h in hs], repeat, "ladder")


def widths(h, degrees):
    """How far the middle of the bar's faces (radius 0.5) travels, in element widths h."""
    return math.radians(degrees) * 0.5 / h


def scaled(b, hs, repeat):
    print("\n## Scaled ladder: the same bars, the twist scaled with h (180° × h / 0.25, 100 "
          "steps), so that the surface travels the same number of element widths on every "
          f"bar ({widths(0.25, 180):.2f})\n")
    table(b, [(f"{h} ({180 * h / 0.25:.4g}°)", h, ["--amount", f"{180 * h / 0.25:.6g}"])
              for h in hs], repeat, "scaled")
    print("\n### Cost per tet against the twist in element widths\n")
    print("| bar `--h` | twist | surface travel (element widths) | tets | CPU s | µs / tet | "
          "attempts / tet | steps above d_max | exit |")
    print("|---|---|---|---|---|---|---|---|---|")
    for h in (0.125, 0.0625):
        for k in range(4):  # π, 2π, 4π and 8π element widths
            degrees = 45 * 2**k * h / 0.125
            r = b.run(f"widths_h{h}_{k}", ["--mesh", b.box(h), "--amount", f"{degrees:.6g}"])
            n = r["tets_in"]
            print(f"| {h} | {degrees:.4g}° | {widths(h, degrees):.2f} | {fmt_int(n)} | "
                  f"{r['cpu']:.1f} | {r['cpu'] / n * 1e6:.0f} | "
                  f"{(r['kept'] + r['rejected']) / n:.1f} | {r['above']} | {r['code']} |",
                  flush=True)


def table(b, rows, repeat, name):
    """One row per (label, h, extra run arguments), then the cost exponents."""
    if repeat > 1:
        print(f"(Each bar run {repeat} times: CPU and peak B / tet are the medians, the CPU "
              "range in brackets; the runs are deterministic, so every other column is the "
              "same in each.)\n")
    print("| bar `--h` " + HEAD)
    print("|---" + RULE)
    xs, ys, zs = [], [], []
    for label, h, extra in rows:
        runs = [b.run(f"{name}_h{h}", ["--mesh", b.box(h)] + extra) for _ in range(repeat)]
        cpus = sorted(x["cpu"] for x in runs)
        r = dict(runs[0], cpu=cpus[len(cpus) // 2],
                 rss=sorted(x["rss"] for x in runs)[len(runs) // 2])
        if any((x["kept"], x["rejected"], x["tets_out"]) != (r["kept"], r["rejected"], r["tets_out"])
               for x in runs):
            r["code"] = f"{r['code']} (runs differ!)"
        row = row_of(r)
        if repeat > 1:
            cells = row.split(" | ")
            cells[1] += f" ({cpus[0]:.1f}–{cpus[-1]:.1f})"
            row = " | ".join(cells)
        print(f"| {label} | " + row, flush=True)
        xs.append(math.log(r["tets_in"]))
        ys.append(math.log(r["cpu"]))
        zs.append(math.log(max(r["kept"] + r["rejected"], 1)))
    if len(xs) >= 2:
        rest = (f", and {slope_of(xs[1:], zs[1:]):.2f} without the smallest mesh"
                if len(xs) >= 3 else "")
        print(f"\nCost exponent (least-squares slope of log CPU over log tets, "
              f"{len(xs)} meshes): **{slope_of(xs, ys):.2f}**; of the attempts (kept + "
              f"rejected), which take most of a run: {slope_of(xs, zs):.2f}{rest}")


def slope_of(xs, ys):
    """The least-squares slope of ys over xs."""
    mx, my = sum(xs) / len(xs), sum(ys) / len(ys)
    return sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sum((x - mx) ** 2 for x in xs)


JOBS = [
    ("twist 180° / 360 steps, d_max 50", ["--deform", "twist", "--amount", "180", "--steps", "360",
                                          "--threshold", "50"]),
    ("stretch 1.7× / 300 steps, d_max 40", ["--deform", "stretch", "--amount", "1.7", "--steps",
                                            "300", "--threshold", "40"]),
]


def jobs(b):
    print("\n## The thesis's two jobs\n")
    print("| mesh | job " + HEAD)
    print("|---|---" + RULE)
    for mesh_name, mesh_args in [("built-in bar", ["--mesh", "builtin:bar"]),
                                 ("gmsh bar (clmax 0.16)", ["--mesh", b.gmsh_bar()])]:
        for k, (job, extra) in enumerate(JOBS):
            r = b.run(f"job_{mesh_name.split()[0]}_{k}", mesh_args, extra)
            print(f"| {mesh_name} | {job} | " + row_of(r), flush=True)


def peer(b, hs):
    print("\n## Peer: one CGAL `tetrahedral_isotropic_remeshing` iteration (target edge length h)\n")
    print("| mesh | tets | CGAL: cells out | CGAL CPU s (remeshing only) | revmesh run CPU s "
          "(twist 180° / 100 steps) | ratio |")
    print("|---|---|---|---|---|---|")
    cases = [(f"bar --h {h}", b.box_medit(h), h, ["--mesh", b.box(h)]) for h in hs]
    cases.append(("built-in bar", b.box_medit(0.25), 0.25, ["--mesh", "builtin:bar"]))
    cases.append(("gmsh bar (clmax 0.16)", b.gmsh_bar("mesh"), 0.16, ["--mesh", b.gmsh_bar()]))
    for name, medit, h, run_args in cases:
        p = b.peer_run(medit, h)
        r = b.run(f"peer_{name.replace(' ', '_')}", run_args)
        print(f"| {name} | {fmt_int(r['tets_in'])} | {fmt_int(p['cells_out'])} | {p['cpu']:.2f} "
              f"({p['remesh']:.2f}) | {r['cpu']:.2f} | {r['cpu'] / p['cpu']:.1f}× |", flush=True)


def idle(b, h):
    print(f"\n## A step with nothing to remesh (bar --h {h} twisted by 1° only, d_max 45)\n")
    print("| steps | CPU s | ops kept | difference per step per tet |")
    print("|---|---|---|---|")
    runs = {}
    for steps in (10, 110):
        r = b.run(f"idle_{steps}", ["--mesh", b.box(h)], ["--steps", str(steps), "--amount", "1"])
        runs[steps] = r
        print(f"| {steps} | {r['cpu']:.2f} | {r['kept']} | |", flush=True)
    per = (runs[110]["cpu"] - runs[10]["cpu"]) / 100 / runs[10]["tets_in"] * 1e6
    print(f"| 110 − 10 | | | **{per:.3f} µs** per tet per step |")


def replay(b):
    print("\n## Replay: the trace of the bar --h 0.125 twisted 180° in 40 steps\n")
    out = os.path.join(b.data, "runs", "replay_trace")
    shutil.rmtree(out, ignore_errors=True)
    trace = os.path.join(b.data, "replay_h0.125_40.jsonl")
    mesh = b.box(0.125)
    # (This run may end with steps that have inverted tets, exit 4: its trace is valid.)
    subprocess.run([b.revmesh, "run", "--mesh", mesh, "--steps", "40", "--frames", "none",
                    "--quiet", "--trace", trace, "--out", out], capture_output=True)
    lines = sum(1 for _ in open(trace))
    size = os.path.getsize(trace)
    # A replay takes well under a second, and one sample on a shared VM can be a quarter
    # off: the median of five, with the range.
    print("| direction | lines | MB | CPU s (median of 5; range) | lines / s | exit |")
    print("|---|---|---|---|---|---|")
    for flags, name in [([], "forward"), (["--reverse"], "forward + reverse")]:
        cpus, codes = [], set()
        for _ in range(5):
            code, cpu, rss, wall, err = timed([b.revmesh, "replay", "--mesh", mesh, "--trace",
                                               trace] + flags)
            cpus.append(cpu)
            codes.add(code)
        cpus.sort()
        med = cpus[2]
        print(f"| {name} | {fmt_int(lines)} | {size / 1e6:.1f} | {med:.2f} ({cpus[0]:.2f}–"
              f"{cpus[-1]:.2f}) | {lines / max(med, 1e-9):,.0f} | "
              f"{','.join(str(c) for c in sorted(codes))} |", flush=True)


def big(b):
    print("\n## The ~100k-tet bar (h = 1/18) twisted 180° in 360 steps\n")
    print("| bar " + HEAD)
    print("|---" + RULE)
    r = b.run("big", ["--mesh", b.box(1 / 18)], ["--steps", "360"])
    print("| h = 1/18 | " + row_of(r), flush=True)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--revmesh", default=os.path.join(ROOT, "build", "reference", "revmesh"))
    ap.add_argument("--peer", default=None, help="bench_cgal_peer binary (for `peer`)")
    ap.add_argument("--data", default=os.path.join(ROOT, "build-bench-data"))
    ap.add_argument("--only", default="ladder,jobs,peer,idle,replay")
    ap.add_argument("--ladder-h", default="0.25,0.125,0.0833,0.0625,0.05")
    ap.add_argument("--peer-h", default="0.0625")
    ap.add_argument("--idle-h", default="0.0625")
    ap.add_argument("--repeat", type=int, default=1,
                    help="run each ladder bar this many times and report the median CPU "
                         "(one sample on a shared VM can be a quarter off)")
    args = ap.parse_args()
    b = Bench(args)
    sections = args.only.split(",")
    print("# revmesh run benchmark\n")
    print(f"Machine: {machine()}.  ")
    print(f"Binary: `{b.revmesh}`; command: `bench/bench_runs.py {' '.join(sys.argv[1:])}`.  ")
    print("CPU = user + system seconds of the whole process (/usr/bin/time), including reading "
          "the mesh and writing the outputs.")
    t0 = time.time()
    if "ladder" in sections:
        ladder(b, [float(h) for h in args.ladder_h.split(",")], max(1, args.repeat))
    if "jobs" in sections:
        jobs(b)
    if "peer" in sections:
        if not b.peer:
            print("\n(peer skipped: no --peer binary)")
        else:
            peer(b, [float(h) for h in args.peer_h.split(",")])
    if "idle" in sections:
        idle(b, float(args.idle_h))
    if "replay" in sections:
        replay(b)
    if "big" in sections:
        big(b)
    if "scaled" in sections:
        scaled(b, [float(h) for h in args.ladder_h.split(",")], max(1, args.repeat))
    print(f"\n(benchmark wall time {time.time() - t0:.0f} s)")


if __name__ == "__main__":
    main()
