#!/usr/bin/env bash
# Debian's slurm-wlm and munge for `.ci/slurm_test.sh` (as root; a no-op when installed).
# `.ci/run` starts it in the background at the beginning; `.ci/slurm_test.sh` calls it again.
set -euo pipefail
if ! command -v slurmctld > /dev/null || ! command -v munged > /dev/null; then
    echo "installing slurm-wlm and munge"
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -qq
    apt-get install -y -qq slurm-wlm munge > /dev/null
fi
