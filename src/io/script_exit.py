"""How twip's Python scripts end: never with a traceback.

run_guarded(body) runs a script's main: SIGTERM unwinds like KeyboardInterrupt (so every
`finally` removes its temporary file) and then the process dies of that signal, so twip sees
the interruption (exit 128 + n); an OSError (unreadable input, full disk: ENOSPC, EFBIG) is one
line and exit 2; anything else is one line and exit 1 (an internal error).
"""
import os
import signal
import sys


class Stopped(BaseException):
    def __init__(self, signum):
        super().__init__(signum)
        self.signum = signum


def raise_stopped(signum, _frame):
    raise Stopped(signum)


def die_of(signum):
    """Ends the process by `signum` itself, so the caller sees what stopped it."""
    signal.signal(signum, signal.SIG_DFL)
    os.kill(os.getpid(), signum)
    sys.exit(128 + signum)


def die_now(signum, _frame):
    """A handler for while nothing is being written: end by the signal at once."""
    die_of(signum)


def shown(part):
    """A message part on one printable line of at most 300 characters (a huge cell must not
    flood stderr, binary garbage must not reach the terminal raw)."""
    text = "".join(c if c.isprintable() else "?" for c in str(part)[:301])
    return text if len(text) <= 300 else text[:297] + "..."


def run_guarded(body, script):
    """body() => its exit code, with the signals and failures above; `script` names the
    script in the messages."""
    signal.signal(signal.SIGTERM, raise_stopped)
    signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        return body()
    except Stopped as s:
        die_of(s.signum)
    except KeyboardInterrupt:
        die_of(signal.SIGINT)
    except OSError as e:
        print("twip: error: %s: %s" % (shown(e.filename or script), shown(e.strerror or e)),
              file=sys.stderr)
        return 2
    except Exception as e:  # noqa: BLE001 - the one place that turns a bug into one line
        print("twip: internal error: %s: %s: %s" % (script, type(e).__name__, shown(e)),
              file=sys.stderr)
        return 1
