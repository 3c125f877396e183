#!/usr/bin/env python3
"""Projects a finished t-DGR/DGR run's wall time onto N threads (issue 21), from what the run measured
and from per-thread speed-ups measured on this machine. A model, not a measurement: each stage is
  replay / S_replay(N) + max(learner / S_learner, generator / S_gen(N)) + eval / S_eval(N) + rest
where the run's own progress.jsonl gives the stage's parts, replay sampling and evaluation split over
whole chunks (256 windows) and episodes (so they scale with N up to their count), the learner of a
replay method runs on L = N // 2 threads (learner_threads in trainer/run_config.cpp) and the generator's
team on the other N - L while the learner runs, each following Amdahl's law with the parallel share p
implied by its measured 2-thread speed-up s2 (p = 2 (1 - 1 / s2), capped at 0.95: beyond 2 threads
neither was measured here, and a batch of 32 rows cut 16 ways is not free). "eval" is everything
after training in a stage (evaluation episodes, the replay-fidelity probe's sampling, checkpoints), split
like the episodes. N >= 2: with one core the learner and the generator would share it, which the model
does not describe.

  scripts/scaling-projection.py RUN [--run-threads 2] [--gen-s2 1.0] [--learner-s2 2.03] [--threads 2,4,...]

--gen-s2: the generator's 2-thread training speed-up for the run's U-net layout (tdgr_bench_unet
--no-sampling --train-threads 2 against 1: small 1.0, quarter 1.35, paper 1.36 on this machine; the small
one with --gen-shards 2: 1.34). --learner-s2: the learner's (tdgr_bench_learner --threads 2 against 1:
2.03 on this machine, bench/learner_vs_torch.sh).
"""
import argparse
import json
import math
import os
import sys


def stage_parts(progress):
    """Per stage: seconds of replay, learner, generator, eval and the rest, from progress.jsonl."""
    stages = {}
    prev_eval = 0.0
    rows = [json.loads(line) for line in open(progress)]
    for r in rows:
        s = r.get("stage")
        if s is None or r.get("phase") == "binary":
            continue
        st = stages.setdefault(s, {"first": {}, "last": {}, "windows": 0})
        ph = r["phase"]
        st["first"].setdefault(ph, r["time_s"])
        st["last"][ph] = r["time_s"]
        if ph == "replay":
            st["windows"] = r.get("generated_windows", 0)
    out = []
    for s in sorted(stages):
        st = stages[s]
        end = st["last"].get("eval", st["last"].get("generator", prev_eval))
        wall = end - prev_eval
        replay = st["first"].get("replay", prev_eval) - prev_eval if "replay" in st["first"] else 0.0
        train_start = min(st["first"].get(p, end) for p in ("learner", "generator"))
        learner = st["last"].get("learner", train_start) - train_start
        generator = st["last"].get("generator", train_start) - train_start
        train_end = max(st["last"].get("learner", 0), st["last"].get("generator", 0))
        evaluation = end - train_end
        rest = max(0.0, wall - replay - max(learner, generator) - evaluation)
        out.append(dict(stage=s, wall=wall, replay=replay, learner=learner, generator=generator,
                        eval=evaluation, rest=rest, windows=st["windows"]))
        prev_eval = end
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("run")
    ap.add_argument("--run-threads", type=int, default=None, help="threads the run used (default: its config.json)")
    ap.add_argument("--gen-s2", type=float, default=1.0)
    ap.add_argument("--learner-s2", type=float, default=2.03)
    ap.add_argument("--threads", default="2,4,8,16,32,64")
    ap.add_argument("--episodes", type=int, default=1000, help="evaluation episodes per stage (100 x 10 tasks)")
    a = ap.parse_args()
    progress = os.path.join(a.run, "progress.jsonl")
    if not os.path.exists(progress):
        sys.exit(f"{progress}: no such file (a run folder was expected)")
    run_threads = a.run_threads or json.load(open(os.path.join(a.run, "config.json"))).get("threads", 1)
    def share(s2):
        return max(0.0, min(0.95, 2 * (1 - 1 / s2)))

    def amdahl(p, threads):
        return 1 / ((1 - p) + p / threads)

    p_gen, p_learner = share(a.gen_s2), share(a.learner_s2)
    parts = stage_parts(progress)
    measured = sum(p["wall"] for p in parts)
    print(f"{a.run}: {len(parts)} stages, {measured:.0f} s measured on {run_threads} threads; "
          f"parallel share p: generator {p_gen:.2f} (2-thread speed-up {a.gen_s2:.2f}), "
          f"learner {p_learner:.2f} ({a.learner_s2:.2f})")
    print(f"{'threads':>7} {'projected s':>12} {'vs measured':>12} {'replay':>8} {'train':>8} {'eval+':>8} {'rest':>8}")
    for n in (int(x) for x in a.threads.split(",")):
        tot = dict(replay=0.0, train=0.0, eval=0.0, rest=0.0)
        for p in parts:
            chunks = max(1, math.ceil(p["windows"] / 256))
            s_replay = min(n, chunks) / min(run_threads, chunks)
            s_eval = min(n, a.episodes) / min(run_threads, a.episodes)
            # measured: the learner on one thread, the generator on the other (on 2 threads)
            learner_threads = max(1, n // 2)
            s_learner = amdahl(p_learner, learner_threads)
            s_gen = amdahl(p_gen, max(1, n - learner_threads))
            tot["replay"] += p["replay"] / s_replay
            tot["train"] += max(p["learner"] / s_learner, p["generator"] / s_gen)
            tot["eval"] += p["eval"] / s_eval
            tot["rest"] += p["rest"]
        total = sum(tot.values())
        print(f"{n:>7} {total:>12.0f} {measured / total:>11.2f}x {tot['replay']:>8.0f} {tot['train']:>8.0f} "
              f"{tot['eval']:>8.0f} {tot['rest']:>8.0f}")


if __name__ == "__main__":
    main()
