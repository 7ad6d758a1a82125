#!/usr/bin/env bash
# Idempotent set-up: project virtual environment, pinned packages, and a Vulkan
# driver SAPIEN can render with on a CPU. Safe to run again; it skips what is done.
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
VENV="$ROOT/.venv"
STAMP="$VENV/.vigil-setup"
PYTHON_BIN="${VIGIL_PYTHON:-python3.11}"
BACKPORTS_LIST=/etc/apt/sources.list.d/vigil-bookworm-backports.list

log() { printf '[vigil setup] %s\n' "$*" >&2; }
die() { printf '[vigil setup] error: %s\n' "$*" >&2; exit 1; }

want_stamp() {
  cat "$ROOT/pyproject.toml" "$ROOT/scripts/bootstrap.sh" | sha256sum | cut -d' ' -f1
}

ensure_venv() {
  command -v "$PYTHON_BIN" >/dev/null || die "$PYTHON_BIN not found: install Python 3.11 or set VIGIL_PYTHON"
  if [[ ! -x "$VENV/bin/python" ]]; then
    log "creating virtual environment in .venv"
    "$PYTHON_BIN" -m venv "$VENV"
  fi
  if [[ "$(cat "$STAMP" 2>/dev/null || true)" != "$(want_stamp)" ]]; then
    log "installing pinned packages (first run takes a few minutes)"
    # -qq: errors only (pip and setuptools warn about index locations and editable installs)
    "$VENV/bin/python" -m pip install -qq --upgrade pip
    "$VENV/bin/python" -m pip install -qq -e "$ROOT[dev,distributed,rerun]"
    want_stamp > "$STAMP"
    DID+=("packages installed")
  fi
}

can_render() {
  # in a subshell whose stderr is discarded: the shell's own "Segmentation fault" line goes there too
  ( "$VENV/bin/python" - <<'PY' ) >/dev/null 2>&1
import warnings
warnings.simplefilter("ignore")
import sapien
scene = sapien.Scene()
camera = scene.add_camera("probe", 8, 8, 1.0, 0.01, 10.0)
scene.update_render()
camera.take_picture()
camera.get_picture("Color")  # read back: a picture still in flight crashes lavapipe at exit
PY
}

install_mesa_backports() {
  [[ "$(id -u)" == 0 ]] || die "SAPIEN finds no Vulkan device. As root, install Mesa >= 24.3 \
(Debian 12: apt-get install -t bookworm-backports mesa-vulkan-drivers libvulkan1), then run again."
  grep -q 'VERSION_CODENAME=bookworm' /etc/os-release 2>/dev/null || die "SAPIEN finds no Vulkan \
device and this is not Debian 12: install a Vulkan driver with VK_KHR_external_semaphore_fd \
(Mesa lavapipe >= 24.3, or a GPU driver), then run again."
  log "installing Mesa's Vulkan drivers from bookworm-backports (Debian 12's Mesa 22.3 cannot render)"
  echo "deb http://deb.debian.org/debian bookworm-backports main" > "$BACKPORTS_LIST"
  DEBIAN_FRONTEND=noninteractive apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq -t bookworm-backports \
    mesa-vulkan-drivers libvulkan1 >/dev/null
}

ensure_vulkan() {
  [[ -f "$VENV/.vigil-vulkan-ok" ]] && return 0
  if ! can_render; then
    install_mesa_backports
    can_render || die "SAPIEN still finds no Vulkan device after installing Mesa from backports"
    DID+=("Mesa's Vulkan driver installed")
  fi
  DID+=("SAPIEN renders")
  touch "$VENV/.vigil-vulkan-ok"
}

DID=()
ensure_venv
ensure_vulkan
if ((${#DID[@]})); then
  printf -v done_list '%s, ' "${DID[@]}"
  log "set-up done: ${done_list%, }"
fi
