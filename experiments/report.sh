#!/usr/bin/env bash
# The figures of README and docs/: scripts/report/report.py over what results/ keeps, one report per experiment:
#   results/report/risky_bridge/  the risk testbed: DPPO-Wang's ten seeds, the baselines and the
#                                 critic's calibration (results/risk_testbed/{wang,cvar,ppo})
#   results/report/rough/         the rough-terrain quadruped runs, one group per method, and their
#                                 tables once evaluated
#   results/report/weak_robot/    the refusal on a weaker robot (experiments/weak_robot.sh)
#   results/report/weak_robot_variants/  its fine-tunes t45s, t45b (two seeds), t45p (a fresh
#                                 optimiser; the critic seeing beta; ppo.terminal_premium), and
#                                 p80 (ppo.terminal_premium on the 80 N m robot)
#   results/report/weak_robot_f80/  f80: p80 with a reward for a fall, three seeds
#   results/report/comparison_flat/  experiment A's training curves, and beside its runs
#                                 results/algorithm_comparison/flat/{table.md,curves.png} (the evaluations)
#   results/report/comparison_rough/ the same on rough terrain, with the risk sweeps of
#                                 `algorithm_comparison.sh sweep rough` (experiment B)
#   results/report/critic_calibration/  the critic at the step and on training's terrain against
#                                 the returns realised (experiments/critic_calibration.sh)
#   results/report/experiment_b/  experiment B's figure: the DPPO family at N = 200 quantiles
#                                 and the PPO baselines (experiment_b_n100/: the family at N = 100)
#   results/report/critic_training/  the critic issue's training changes (experiments/critic_training.sh)
#   results/report/navigation/    routes on the course with beta planners (docs/experiments/navigation.md)
#   results/report/anymal_c/      the paper's robot (experiments/anymal_c.sh): its runs, the critic's
#                                 calibration during their training, their tables
#   experiments/report.sh         (REPORT_DIR=DIR: the reports into DIR instead, results/ untouched:
#                                 how tests/check_report_figures.sh checks that no figure changes)
set -euo pipefail
cd "$(dirname "$0")/.."
root="${REPORT_DIR:-results/report}"
report() {
  local out=$1 title=$2
  shift 2
  local inputs=()
  for path in "$@"; do [ -e "$path" ] && inputs+=("$path"); done
  [ ${#inputs[@]} -gt 0 ] && /usr/bin/python3 scripts/report/report.py "${inputs[@]}" --out "$out" \
    --title "$title"
  return 0
}
rm -rf "$root"
report "$root/risky_bridge" "dppo: risky_bridge (DPPO-Wang on 10 seeds, DPPO-CVaR, PPO)" \
  results/risk_testbed/{wang,cvar,ppo}
report "$root/rough" "dppo: the quadruped on rough terrain" results/locomotion_rough
report "$root/weak_robot" "dppo: the alive-x2 policy (80 N m) and its fine-tunes on a 45 N m robot" \
  results/locomotion_rough/wang_alive2 results/refusal_study/t45/seed{1,2}
report "$root/weak_robot_variants" \
  "dppo: fine-tunes from a fresh optimiser on the 45 N m robot (as before, the critic seeing beta, a fall at the expected value) and on the 80 N m one (a fall at the expected value)" \
  results/refusal_study/t45s/seed1 results/refusal_study/t45b/seed{1,2} \
  results/refusal_study/t45p/seed1 results/refusal_study/p80/seed1
report "$root/weak_robot_f80" \
  "dppo: the 80 N m robot fine-tuned with a reward of -5 for a fall (f80), three seeds" \
  results/refusal_study/f80/seed{1,2,3}
report "$root/critic_calibration" \
  "dppo: the critic at the step against what followed (calibration where the refusal is tested)" \
  results/critic_calibration
report "$root/comparison_flat" "dppo: experiment A on flat ground (one budget)" \
  results/algorithm_comparison/flat
rough=results/algorithm_comparison/rough
report "$root/comparison_rough" "dppo: experiments A and B on rough terrain (one budget)" \
  "$rough"
report "$root/experiment_b" "dppo: experiment B, the DPPO family at N = 200 quantiles and the PPO baselines" \
  "$rough"/{dppo_wang,dppo_wang_qh,dppo_wang_srl,dppo_wang_1step,dppo_cvar,ppo,ppo1,ppo2}
report "$root/experiment_b_n100" "dppo: experiment B, the DPPO family at N = 100 quantiles" \
  "$rough"/{dppo_wang_n100,dppo_wang_qh_n100,dppo_wang_srl_n100,dppo_wang_1step_n100,dppo_cvar_n100,dppo_wang_raw_obs}
report "$root/critic_training" "dppo: the critic issue's training changes: tall steps (three fine-tunes), the critic seeing beta (from scratch)" \
  results/critic_calibration/alive2_1575/step_up.json results/critic_training/tall_steps \
  results/critic_training/sees_beta
report "$root/navigation" "dppo: risk-aware navigation, beta planners on the obstacle course" \
  results/navigation
report "$root/anymal_c" "dppo: the paper's robot (ANYbotics' URDF, legged_gym's ANYdrive network)" \
  results/anymal_c/*/
[ -n "${REPORT_DIR:-}" ] && exit 0  # the comparison tables live beside their runs
for terrain in flat rough; do
  if [ -d "results/algorithm_comparison/$terrain" ]; then
    /usr/bin/python3 experiments/comparison_table.py "results/algorithm_comparison/$terrain" > /dev/null
  fi
done
