"""The console script's exit: main's status, with the process's objects frozen so that the
interpreter's shutdown does not walk them (wheelbrake.cli.main.command)."""

import gc

from wheelbrake.cli.main import command, main


def test_the_console_script_returns_mains_status_and_freezes_the_objects(capsys):
    gc.unfreeze()  # nothing frozen before: what is after, command froze
    assert gc.get_freeze_count() == 0
    try:
        assert command(["run", "no_such_scenario"]) == 2
        assert gc.get_freeze_count() > 0
    finally:
        gc.unfreeze()
    assert capsys.readouterr().err.startswith("wheelbrake: error: ")


def test_main_called_in_a_process_that_goes_on_leaves_the_collector_alone(capsys):
    before = gc.get_freeze_count()
    assert main(["run", "no_such_scenario"]) == 2
    assert gc.get_freeze_count() == before
