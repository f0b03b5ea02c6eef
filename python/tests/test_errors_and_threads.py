"""Bad input as tviv.InputError with the command's line; the GIL released during work; progress
callbacks, and a raising one aborting the run; Ctrl-C stopping a run."""
import _thread
import math
import threading
import time

import pytest

import tviv


def command_line(cli, *args):
    code, _, err = cli(*args)
    assert code == 2
    line = err.strip().splitlines()[-1]
    assert line.startswith("tviv: ")
    return line[len("tviv: "):]


def test_input_error_is_a_value_error():
    assert issubclass(tviv.InputError, ValueError)


@pytest.mark.parametrize("alpha,beta", [(12, 8), (math.nan, 8)])
def test_bad_interval_carries_the_commands_message(ramp, cli, tmp_path, alpha, beta):
    with pytest.raises(tviv.InputError) as e:
        tviv.extract(ramp, alpha, beta)
    assert str(e.value) == command_line(cli, "extract", "--data", "ramp", "--alpha", str(alpha),
                                        "--beta", str(beta), "-o", str(tmp_path / "x.tv4"))


def test_missing_file_carries_the_commands_message(cli, tmp_path):
    missing = str(tmp_path / "absent.vti")
    with pytest.raises(tviv.InputError) as e:
        tviv.read_series(missing)
    assert missing in str(e.value)
    assert str(e.value) == command_line(cli, "extract", "--data", missing, "--alpha", "0",
                                        "--beta", "1", "-o", str(tmp_path / "x.tv4"))


def test_unknown_synthetic_name_lists_the_names():
    with pytest.raises(tviv.InputError, match="ramp"):
        tviv.synthetic("no-such-field")


def test_gil_is_released_during_extraction():
    series = tviv.synthetic("blobs", dims=(24, 24, 24), steps=3)
    count = 0
    stop = threading.Event()

    def counter():
        nonlocal count
        while not stop.is_set():
            count += 1
            time.sleep(0.001)

    thread = threading.Thread(target=counter)
    thread.start()
    while count == 0:
        time.sleep(0.001)
    before = count
    start = time.monotonic()
    tviv.extract(series, 20, 40)
    seconds = time.monotonic() - start
    during = count - before
    stop.set()
    thread.join()
    # Holding the GIL, the thread could run only at the call's edges (a few increments); released,
    # it ticks every ~1 ms of the extraction. Half a tick per 4 ms leaves room for a loaded machine.
    assert seconds > 0.2, "the extraction is too short to show anything"
    assert during >= seconds * 1000 / 8, (during, seconds)


def test_progress_is_called_per_step_pair():
    series = tviv.synthetic("linear", dims=(5, 5, 5), steps=4)
    calls = []
    tviv.extract(series, 1, 2, progress=lambda done, total: calls.append((done, total)))
    assert calls == [(1, 3), (2, 3), (3, 3)]
    calls.clear()
    tviv.render(series, 1, 2, width=16, height=16, progress=lambda d, t: calls.append((d, t)))
    assert calls == [(1, 3), (2, 3), (3, 3)]


def test_an_exception_in_progress_aborts_the_run():
    series = tviv.synthetic("linear", dims=(5, 5, 5), steps=4)
    calls = []

    def stop_at_first(done, total):
        calls.append(done)
        raise KeyError("stop here")

    with pytest.raises(KeyError, match="stop here"):
        tviv.extract(series, 1, 2, progress=stop_at_first)
    assert calls == [1]  # aborted: no later pair was reported
    assert tviv.extract(series, 1, 2).simplex_count > 0  # and the module is fine afterwards


def test_ctrl_c_stops_a_run_between_step_pairs():
    # The progress callback is a builtin (dict.__setitem__): calling it runs no Python bytecode,
    # so Python itself never looks at pending signals during the call; only the module's own
    # check between pairs can. A thread presses "Ctrl-C" once the first pair is done.
    series = tviv.synthetic("blobs", dims=(12, 12, 12), steps=40)
    done = {}

    def press_ctrl_c():
        while not done:
            time.sleep(0.001)
        _thread.interrupt_main()

    presser = threading.Thread(target=press_ctrl_c)
    presser.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            tviv.extract(series, 20, 40, progress=done.__setitem__)
    finally:
        presser.join()
    # Without the check the run finishes all 39 pairs and the interrupt comes after it.
    assert 1 <= len(done) < 39, len(done)
