"""A Rust panic inside a binding surfaces as PseudonoiseError and leaves the interpreter
running. No input reaches a panic in the library, so the private test hook
`pseudonoise._native._panic_for_test` (src/test_hook.rs) panics on purpose inside the same
catch_unwind wrapper (`guarded`) every binding runs its work in."""

import subprocess
import sys
import threading

import pytest

import pseudonoise as pn
from pseudonoise import _native


@pytest.mark.parametrize("detached", [False, True])
def test_panic_becomes_pseudonoise_error(detached):
    with pytest.raises(pn.PseudonoiseError) as e:
        _native._panic_for_test("boom 42", detached)
    assert isinstance(e.value, ValueError)
    assert str(e.value) == "internal error in pseudonoise (please report it): boom 42"
    # The module works on afterwards.
    assert float(pn.predict(0.5, mode="interpolate")["std"]) > 0


def test_hook_is_private():
    assert "_panic_for_test" not in pn.__all__ and not hasattr(pn, "_panic_for_test")


def test_interpreter_survives_in_a_fresh_process():
    # Without the wrapper PyO3 would raise its PanicException (a BaseException, which `except
    # ValueError` lets through), and a panic across a plain FFI boundary would abort the
    # process: a child interpreter that catches the error and goes on, exit status 0.
    code = (
        "import pseudonoise as pn\n"
        "from pseudonoise import _native\n"
        "try:\n"
        "    _native._panic_for_test('child', True)\n"
        "except ValueError as e:\n"
        "    print('caught:', e)\n"
        "print('alive', float(pn.predict(0.25, mode='extrapolate')['std']))\n"
    )
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stderr
    lines = r.stdout.splitlines()
    assert lines[0] == "caught: internal error in pseudonoise (please report it): child"
    assert lines[1].startswith("alive ")


def test_panic_in_another_thread():
    # Raised in the thread that called, while the main thread holds on: the GIL is released
    # during the call and re-acquired for the exception.
    seen = []

    def worker():
        try:
            _native._panic_for_test("thread", True)
        except pn.PseudonoiseError as e:
            seen.append(str(e))

    t = threading.Thread(target=worker)
    t.start()
    t.join(timeout=30)
    assert seen == ["internal error in pseudonoise (please report it): thread"]
