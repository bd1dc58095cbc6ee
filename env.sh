# Source this file (`source env.sh`) to use the ESNI workspace from the current shell.
#
# It puts the venv (a ROS 2 Jazzy prefix made of PyPI wheels) and the colcon install space on
# the paths, and provides a `ros2` stand-in where no real ros2 is installed. ./esni sources it
# too. Create the venv and the install space first with `./esni build`.

ESNI_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]:-$0}")" && pwd)"
export ESNI_ROOT
ESNI_VENV="$ESNI_ROOT/.venv"

_esni_prepend() {  # _esni_prepend VAR DIR: put DIR first in the colon list VAR, once
  local current="${!1:-}"
  case ":$current:" in
    *":$2:"*) ;;
    *) export "$1=$2${current:+:$current}" ;;
  esac
}

if [ ! -x "$ESNI_VENV/bin/python" ]; then
  echo "env.sh: $ESNI_VENV does not exist yet: run ./esni build first" >&2
else
  export VIRTUAL_ENV="$ESNI_VENV"
  _esni_prepend PATH "$ESNI_VENV/bin"
  _esni_prepend AMENT_PREFIX_PATH "$ESNI_VENV"
  _esni_prepend CMAKE_PREFIX_PATH "$ESNI_VENV"
  if [ -f "$ESNI_ROOT/install/setup.bash" ]; then
    # colcon's setup files read unset variables: relax `set -u` while sourcing them.
    case $- in *u*) _esni_nounset=1; set +u ;; *) _esni_nounset= ;; esac
    # shellcheck disable=SC1091
    . "$ESNI_ROOT/install/setup.bash"
    [ -n "$_esni_nounset" ] && set -u
    unset _esni_nounset
  fi
  # The ros2cli stand-in, only where no real `ros2` exists (ros2cli is not published as wheels).
  _esni_standin="$ESNI_ROOT/install/esni_bringup/lib/esni_bringup/ros2"
  _esni_found="$(command -v ros2 2>/dev/null || true)"
  if [ -x "$_esni_standin" ] && { [ -z "$_esni_found" ] || [ "$_esni_found" = "$ESNI_VENV/esni-bin/ros2" ]; }; then
    mkdir -p "$ESNI_VENV/esni-bin"
    ln -sf "$_esni_standin" "$ESNI_VENV/esni-bin/ros2"
    _esni_prepend PATH "$ESNI_VENV/esni-bin"
  fi
  unset _esni_standin _esni_found
  export ROS_AUTOMATIC_DISCOVERY_RANGE="${ROS_AUTOMATIC_DISCOVERY_RANGE:-LOCALHOST}"
fi
unset -f _esni_prepend
