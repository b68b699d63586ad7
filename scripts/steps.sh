# step NAME COMMAND...: runs COMMAND, recording its wall time; steps_table prints them.
# Sourced by scripts/test.sh and scripts/sanitizers.sh.
step_names=() step_seconds=()
step() {
  local name=$1 start=$SECONDS
  shift
  echo "== $name"
  "$@"
  step_names+=("$name")
  step_seconds+=($((SECONDS - start)))
}
steps_table() {
  local i total=0
  echo "== time of each step (s)"
  for i in "${!step_names[@]}"; do
    printf '%6d  %s\n' "${step_seconds[$i]}" "${step_names[$i]}"
    total=$((total + step_seconds[i]))
  done
  printf '%6d  in all\n' "$total"
}
