# Sourced by the bench scripts that run one job per core on the 2-core VM:
# `two_at_a_time_started PID` after starting a job in the background waits
# for the pair once two are running; `two_at_a_time_finish` waits for what
# is left. Each job is waited for on its own, so that a failed one stops a
# script under `set -e`.
two_at_a_time_jobs=()
two_at_a_time_started() {
  two_at_a_time_jobs+=("$1")
  if (( ${#two_at_a_time_jobs[@]} == 2 )); then two_at_a_time_finish; fi
}
two_at_a_time_finish() {
  local job
  for job in "${two_at_a_time_jobs[@]}"; do wait "$job"; done
  two_at_a_time_jobs=()
}
