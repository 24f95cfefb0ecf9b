# Copyright 2026 The steer_feedback authors
#
# Licensed under the Apache License, Version 2.0 (the "License");
# you may not use this file except in compliance with the License.
# You may obtain a copy of the License at
#
#     http://www.apache.org/licenses/LICENSE-2.0
#
# Unless required by applicable law or agreed to in writing, software
# distributed under the License is distributed on an "AS IS" BASIS,
# WITHOUT WARRANTIES OR CONDITIONS OF ANY KIND, either express or implied.
# See the License for the specific language governing permissions and
# limitations under the License.

"""
The signals that stop the node, and a quiet exit before it exists.

STOP_SIGNALS are every catchable signal whose default action ends the
process (signal(7): Term or Core), except:

* SIGKILL and SIGSTOP, which cannot be caught;
* SIGABRT, SIGBUS, SIGFPE, SIGILL, SIGSEGV, SIGSYS, SIGTRAP: faults of the
  process itself; a handler would return into the faulting instruction
  (Python's faulthandler reports them);
* SIGPIPE and SIGXFSZ, which Python ignores from start-up (a write then
  fails with an error instead): they never ended the node, and a closed
  log pipe or a full disk must not stop the wheel.

Real-time signals (SIGRTMIN..SIGRTMAX) end a process by default too, and are
in.  Python names SIGSTKFLT only from 3.11; before that it is taken by its
number, 16 on the Linux architectures that share asm-generic's numbering
(x86, Arm, RISC-V, POWER, s390).  No ROS import, so that the entry module
can install quiet_exit before rclpy loads.
"""

import platform
import signal
import sys

_NAMED = ('SIGHUP', 'SIGINT', 'SIGQUIT', 'SIGUSR1', 'SIGUSR2', 'SIGALRM',
          'SIGTERM', 'SIGSTKFLT', 'SIGVTALRM', 'SIGPROF', 'SIGXCPU', 'SIGIO',
          'SIGPWR', 'SIGEMT', 'SIGLOST')
_REALTIME = tuple(range(signal.SIGRTMIN, signal.SIGRTMAX + 1)) if hasattr(
    signal, 'SIGRTMIN') else ()
_GENERIC_LINUX = ('x86_64', 'i686', 'aarch64', 'armv7l', 'armv8l', 'riscv64',
                  'ppc64le', 's390x')
_STKFLT_BY_NUMBER = {16} if (
    not hasattr(signal, 'SIGSTKFLT') and sys.platform.startswith('linux')
    and platform.machine() in _GENERIC_LINUX) else set()
STOP_SIGNALS = tuple(sorted(
    {getattr(signal, name) for name in _NAMED if hasattr(signal, name)}
    | _STKFLT_BY_NUMBER | set(_REALTIME)))


def install(handler):
    """Make handler(signum, frame) the action of every stop signal."""
    for signum in STOP_SIGNALS:
        signal.signal(signum, handler)


def quiet_exit(signum, frame):
    """Leave at once, without a traceback: nothing is commanded yet."""
    raise SystemExit(128 + signum)
