"""Which grasps hold the hammer? Propose, analyse, check the best ones in MuJoCo.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/pick_the_hammer.py [out_dir]

(after `make build`; or with the package installed, plain `python3`).
"""
import sys

import numpy as np

import graspscore as gs

out = sys.argv[1] if len(sys.argv) > 1 else "hammer-python"

# 1. The object and 40 antipodal grasp candidates X_OG (poses of the gripper in the object frame).
hammer = gs.load_object("hammer")
proposal = gs.propose(hammer, count=40, seed=1)
poses, widths, ids = proposal["poses"], list(proposal["widths"]), proposal["ids"]
print(f"{hammer.name}: {hammer.mass_kg:.2f} kg, {len(ids)} grasps proposed")

# 2. The torque analysis: per-grasp arrays (N, 3) torques, margins, stability, ranks.
analysis = gs.analyze(hammer, poses, widths=widths, ids=ids, slide_directions=8)
stable = np.flatnonzero(analysis.lift_stable)
print(f"stable for lifting: {len(stable)}, for sliding: {int(analysis.slide_stable.sum())}")
best = np.argsort(analysis.lift_margins)[:5]
for i in best:
    tau = analysis.lift_torques[i]
    print(f"  {analysis.ids[i]}: margin {analysis.lift_margins[i]:.2f}, |tau| {np.linalg.norm(tau):.3f} N·m")

# 3. MuJoCo rollouts of the five best and the five worst (two threads, the GIL released),
#    streamed to a JSON-lines file as they finish.
worst = np.argsort(analysis.lift_margins)[-5:]
chosen = np.concatenate([best, worst])
records = gs.validate(hammer, poses[chosen], widths=[widths[i] for i in chosen], ids=[ids[i] for i in chosen],
                      tests="lift,hold", threads=2, out=f"{out}-rollouts.jsonl")
for r in records:
    if r["test"] == "lift":
        i = ids.index(r["grasp_id"])
        predicted = "stable" if analysis.lift_stable[i] else "unstable"
        print(f"  {r['grasp_id']}: predicted {predicted}, lift {r['outcome']}")

# 4. The analysis file and an HTML report of it with those rollouts.
analysis.write(f"{out}-analysis.json")
summary = gs.report(f"{out}-analysis.json", out, rollouts=f"{out}-rollouts.jsonl")
print("report:", summary["index_html"])
