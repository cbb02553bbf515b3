#!/usr/bin/env python3
"""Writes the sweep files of the comparison in one box (issue 23): python3 make_sweeps.py.
With --lane-arms DIR it writes instead, into DIR, each file with only its lane-evaluated arms
(the VSS-GA, pso_gen, gaco): the sub-sweeps that README.md's "The cheap arms first" runs before
the full files (their runs are the full files' runs, the same configurations).

Each file is seed x arm explicit runs (seed outermost, so that a sweep stopped part-way holds
every arm for its first seeds) crossed with case = [1, 4]; [sweep] box gives every arm the
same box. The files are committed; this script says how they were made and keeps them alike.
"""

WIDE = ("[1e3, 1e6]", "[50.0, 5000.0]", "Kp [1e3, 1e6] x Kv [50, 5000]")
TABLE1 = ("[1000.0, 35000.0]", "[50.0, 220.0]", "Table 1's box Kp [1000, 35000] x Kv [50, 220]")

# (arm, settings): the lane-evaluated arms first (the VSS-GA, pso_gen, gaco: under two minutes
# a run), then the pagmo arms evaluated one simulation at a time (6 to 12 minutes a run).
ARMS = [
    ("recentred", {}),
    ("confined", {"vss_space": '"confined"'}),
    ("vss-off", {"vss": "false"}),
    ("pso_gen", {"algorithm": '"pso_gen"'}),
    ("gaco", {"algorithm": '"gaco"'}),
    ("de", {"algorithm": '"de"'}),
    ("cmaes", {"algorithm": '"cmaes"'}),
    ("xnes", {"algorithm": '"xnes"'}),
    ("sade", {"algorithm": '"sade"'}),
    ("sga", {"algorithm": '"sga"'}),
]
# The restarted cmaes and xnes; vss_space at its default keeps results.csv's columns those of
# the other files (case, seed, vss, vss_space, algorithm, arm), so their sweeps merge in a report.
IPOP = [
    ("cmaes-ipop", {"vss_space": '"recentred"', "algorithm": '"cmaes-ipop"'}),
    ("xnes-ipop", {"vss_space": '"recentred"', "algorithm": '"xnes-ipop"'}),
]

HOW = """#
# How each arm gets the box (docs/BASELINES.md "One box for every arm"): the pagmo arms as
# their bounds and the VSS-GA with VSS off or confined as its original space; the recentred
# VSS-GA starts from Table 1's space and gets the box as its hard limits, so it moves but never
# leaves the box. Generation 0 is the VSS-GA's initial population around the manual gains for
# every arm, snapped to the arm's gene grid (Table 1's for the recentred VSS-GA, the box's for
# the others), so the recentred arm's differs from the others' in the last digits. Population 100 x (200 + 1) = 20 100 evaluations a run, full
# friction, every other setting the method's Table 1.
#
#   vssga sweep --config docs/study/comparison/{name}.toml --out docs/study/comparison/{dir} --jobs 2 --threads 1
#   vssga report docs/study/comparison/{dir}{with_} --arms arm --reference recentred
#
# Rerun the first line to resume. Made by make_sweeps.py.
"""


import os
import sys

LANE_DIR = sys.argv[sys.argv.index("--lane-arms") + 1] if "--lane-arms" in sys.argv else None
LANE_ARMS = {"recentred", "confined", "vss-off", "pso_gen", "gaco"}


def sweep(name, dirname, title, box, plant, seeds, arms, note="", with_=""):
    kp, kv, box_words = box
    if LANE_DIR is not None:
        arms = [(arm, keys) for arm, keys in arms if arm in LANE_ARMS]
        note += (f" Only the lane-evaluated arms of {name}.toml (make_sweeps.py --lane-arms):"
                 f"\n# copy its runs into {dirname}/ with copy_matching_runs.py --from.")
    out = [f"# {title}: every arm searches {box_words}, plant {plant}.{note}"]
    out.append(HOW.format(name=name, dir=dirname, with_=with_).rstrip("\n"))
    out.append("")
    out.append("[sweep]")
    out.append(f'name = "{title}: {box_words}, plant {plant}, cases 1 and 4, seeds '
               f'{seeds[0]}-{seeds[-1]}, 20 100 evaluations, full friction"')
    out.append(f"box = {{ kp = {kp}, kv = {kv} }}")
    out.append("")
    out.append("[base.ga]\npopulation = 100\ngenerations = 200\n")
    out.append("[base.simulation]\nfriction = \"full\"")
    if plant != "ideal":
        out.append(f'plant = "{plant}"')
    out.append("\n[axes]\ncase = [1, 4]\n")
    for seed in seeds:
        for arm, keys in arms:
            out.append("[[runs]]")
            out.append(f'name = "{arm}-seed{seed}"')
            out.append(f'arm = "{arm}"')
            out.extend(f"{k} = {v}" for k, v in keys.items())
            out.append(f"seed = {seed}\n")
    path = f"{name}.toml" if LANE_DIR is None else os.path.join(LANE_DIR, f"{name}.toml")
    with open(path, "w") as f:
        f.write("\n".join(out))


SEVEN = range(1, 8)
FIVE = range(1, 6)
sweep("wide", "wide", "One box, ideal plant", WIDE, "ideal", list(SEVEN), ARMS,
      " The restarted cmaes and xnes are wide_ipop.toml.", " --with docs/study/comparison/wide-ipop")
sweep("wide_ipop", "wide-ipop", "One box, ideal plant, restarted cmaes and xnes", WIDE, "ideal",
      list(SEVEN), IPOP, " Reported with wide.toml's runs.",
      " --with docs/study/comparison/wide")
sweep("table1", "table1", "Table 1's box for every arm, ideal plant", TABLE1, "ideal",
      list(SEVEN), ARMS + IPOP,
      " The runs of VSS off and of the pagmo arms are those of docs/study/baselines and"
      "\n# baselines-seeds67 (the same configurations: copied in, not rerun; see README.md).")
sweep("puma_wide", "puma-wide", "One box, puma plant", WIDE, "puma", list(FIVE), ARMS + IPOP)
sweep("puma_table1", "puma-table1", "Table 1's box for every arm, puma plant", TABLE1, "puma",
      list(FIVE), ARMS + IPOP)
