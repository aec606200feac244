#!/usr/bin/env bash
# Installs the Debian 12 packages for a single-node Slurm cluster (the farm test's), only those
# that are missing. Installing starts no daemon: tests/farm/slurm_cluster.sh starts its own.
# Exit codes: 0 all present (or installed), 1 something is missing and cannot be installed here.
set -euo pipefail
DEPS_NAME=slurm-deps exec bash "$(dirname "${BASH_SOURCE[0]}")/deps.sh" munge slurmctld slurmd slurm-client
