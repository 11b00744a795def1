#!/usr/bin/env python3
"""Data-parallel training on paper: samples per second and time to the rough-terrain policy for
M machines of C cores on 1 and 10 Gbit/s links, from figures measured on this machine
(bench/distributed_e2e.sh, bench/allreduce_bench); one rank per machine with C threads, each
with the config's envs. Assumes the per-core rate holds at C cores (the env pool scales 1.8x on 2)
and a ring all-reduce: 2 (N - 1) / N x bytes / bandwidth + 2 (N - 1) x latency per collective.

  bench/scaling_model.py [--steps-per-core-s R] [--gradient-bytes B] ...
"""
import argparse


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    p.add_argument("--steps-per-core-s", type=float, default=1989.0,
                   help="end-to-end env steps/s per core of one rank (locomotion_rough, 1 rank x 2 "
                        "threads: 3977 steps/s on an AMD EPYC, bench/distributed_e2e.sh)")
    p.add_argument("--envs", type=int, default=1024, help="envs per rank")
    p.add_argument("--steps-per-env", type=int, default=24)
    p.add_argument("--budget", type=float, default=3000 * 1024 * 24,
                   help="samples to the policy (configs/locomotion_rough.toml: 3000 iterations)")
    p.add_argument("--gradient-bytes", type=float, default=4 * 584060,
                   help="one gradient all-reduce: the [512, 256, 128] actor + critic, float32")
    p.add_argument("--minibatch-steps", type=int, default=5 * 4, help="epochs x minibatches")
    p.add_argument("--small-per-step", type=int, default=2,
                   help="small all-reduces per env step (stop agreement, normaliser sums)")
    args = p.parse_args()

    links = {"1 Gbit/s": (125e6, 50e-6), "10 Gbit/s": (1250e6, 20e-6)}  # bytes/s, latency/hop
    print("| machines x cores | link | samples/s | compute s/it | all-reduce s/it | share | "
          "time to %.0fM samples |" % (args.budget / 1e6))
    print("|---|---|---|---|---|---|---|")
    for cores in (2, 16):
        for machines in (1, 4, 16, 64):
            for link, (bandwidth, latency) in links.items():
                if machines == 1 and link != "1 Gbit/s":
                    continue
                local = args.envs * args.steps_per_env
                compute = local / (args.steps_per_core_s * cores)
                n = machines
                hops = 2 * (n - 1)
                ring = (hops / n) * args.gradient_bytes / bandwidth + hops * latency if n > 1 else 0
                small = hops * latency if n > 1 else 0
                comm = args.minibatch_steps * ring + args.steps_per_env * args.small_per_step * small
                it = compute + comm
                rate = machines * local / it
                hours = args.budget / rate / 3600
                print("| %d x %d | %s | %.0f | %.2f | %.3f | %.0f%% | %s |" % (
                    machines, cores, link if n > 1 else "-", rate, compute, comm,
                    100 * comm / it, "%.1f h" % hours if hours >= 1 else "%.0f min" % (hours * 60)))


if __name__ == "__main__":
    main()
