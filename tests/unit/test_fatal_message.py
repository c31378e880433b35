"""A failed solver's message (continuum/foam.py fatal_message): the FOAM FATAL block, or
for a floating point exception the stack and the time it died at, never the start-up
banner line that mentions floating point exceptions."""
from powderbench.continuum.foam import fatal_message

BANNER = ("trapFpe: Floating point exception trapping enabled (FOAM_SIGFPE).\n"
          "fileModificationChecking : Monitoring run-time modified files\n")


def test_a_sigfpe_names_the_stack_and_the_time_not_the_banner():
    log = BANNER + ("Time = 0.0001\n\ndeltaT = 2e-05\nTime = 0.00012\n\n"
                    "#0  Foam::error::printStack(Foam::Ostream&) at ??:?\n"
                    "#1  Foam::sigFpe::sigHandler(int) at ??:?\n"
                    "#2  Foam::divide(Foam::Field<double>&) at ??:?\n")
    text = fatal_message(log)
    assert text.startswith("floating point exception (SIGFPE) at t = 0.00012 s")
    assert "Foam::divide" in text and "trapping enabled" not in text


def test_a_fatal_error_block_wins():
    log = BANNER + "\n--> FOAM FATAL IO ERROR: \nkeyword schedule is undefined\n\nFOAM exiting\n"
    assert fatal_message(log).startswith("--> FOAM FATAL IO ERROR")


def test_otherwise_the_last_lines():
    assert fatal_message(BANNER + "a\nb\nc\n", context_lines=2) == "b\nc"
