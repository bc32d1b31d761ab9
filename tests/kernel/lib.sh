# shellcheck shell=bash
# Shared by the kernel tier's host scripts (source it): errors, stage timing, which kernel, and
# where its cached assets live. Bash only.

kt_dir=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)

kt_die() {
  echo "kernel-tier: error: $*" >&2
  exit 1
}
kt_log() { echo "kernel-tier: $*" >&2; }

# The root of the asset cache; one subdirectory per kernel release.
kt_cache_root() { echo "${MPOS_KERNEL_CACHE:-$HOME/.cache/mpos/kernel}"; }

# The modules the tests need (tests/kernel/modules.list), without comments.
kt_module_names() { sed -e 's/#.*//' -e '/^[[:space:]]*$/d' "$kt_dir/modules.list"; }

# The release Debian's PREEMPT_RT flavour currently depends on (e.g. 6.1.0-58-rt-amd64), from
# the local apt lists: no network. MPOS_KERNEL_RELEASE overrides it.
kt_kernel_release() {
  if [ -n "${MPOS_KERNEL_RELEASE:-}" ]; then
    echo "$MPOS_KERNEL_RELEASE"
    return
  fi
  local image
  image=$(apt-cache depends linux-image-rt-amd64 2>/dev/null |
    awk '$1 == "Depends:" && $2 ~ /^linux-image-[0-9]/ { print $2; exit }')
  [ -n "$image" ] || kt_die "apt knows no linux-image-rt-amd64 (run apt-get update first)"
  echo "${image#linux-image-}"
}

# The version apt would install of package $1 (its candidate), or "" when apt does not know it.
kt_package_version() {
  apt-cache policy "$1" 2>/dev/null | awk '$1 == "Candidate:" && $2 != "(none)" { print $2 }'
}

# Stage timing: kt_stage NAME ends the running stage (printing its seconds) and starts NAME;
# kt_stage "" only ends it. Seconds have a tenth, so a warm stage does not read as 0.
kt_stage_name=""
kt_stage_start=0
kt_stage_report=()
kt_now() { date +%s.%N; }
kt_stage() {
  local now
  now=$(kt_now)
  if [ -n "$kt_stage_name" ]; then
    local line
    line=$(awk -v a="$kt_stage_start" -v b="$now" -v n="$kt_stage_name" \
      'BEGIN { printf "%-12s %7.1f s", n, b - a }')
    kt_stage_report+=("$line")
    echo "kernel-tier: stage $line" >&2
  fi
  kt_stage_name=$1
  kt_stage_start=$now
}
