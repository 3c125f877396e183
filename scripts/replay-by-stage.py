#!/usr/bin/env python3
"""Per task of a replay run: success after its own stage and after every later one, and the replay's
spread ratio after each stage (metrics.json's success_matrix and replay_fidelity), one run a block.
  scripts/replay-by-stage.py RUN [RUN...]   [--task NAME] to show one task only"""
import json
import sys


def main(argv):
    task_only = None
    if "--task" in argv:
        i = argv.index("--task")
        task_only = argv[i + 1]
        del argv[i:i + 2]
    if not argv:
        sys.exit(__doc__)
    for run in argv:
        try:
            m = json.load(open(f"{run}/metrics.json"))
        except (OSError, ValueError) as e:
            sys.exit(f"{run}/metrics.json: {e}")
        tasks, rows = m["tasks"], m["success_matrix"]
        fid = m.get("replay_fidelity") or []
        n_stages = len(m["stages"]) if isinstance(m["stages"], list) else m["stages"]
        print(f"{run}: {m['stages_done']} of {n_stages} stages, average success "
              f"{100 * m['average_success']:.1f} %" if m.get("complete") else
              f"{run}: {m['stages_done']} of {n_stages} stages (running)")
        for k, name in enumerate(tasks):
            if task_only and name != task_only:
                continue
            own = k  # CW10: task k's own stage is stage k
            if own >= len(rows):
                continue
            succ = " ".join(f"{round(100 * rows[s][k]):3d}" for s in range(own, len(rows)))
            spreads = " ".join(f"{st[name]['spread_ratio']:.2f}" for st in fid[own:len(rows)]
                               if st and name in st)
            print(f"  {name:18s} success {succ}")
            if spreads:
                print(f"  {'':18s} spread  {spreads}")


if __name__ == "__main__":
    main(sys.argv[1:])
