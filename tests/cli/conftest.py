import pytest
from click.testing import CliRunner


@pytest.fixture
def runner(monkeypatch):
    monkeypatch.setenv("NO_COLOR", "1")
    monkeypatch.setenv("COLUMNS", "120")
    return CliRunner()


@pytest.fixture
def stop_reset():
    """In-process runs that send themselves a signal: the process-wide record cleared afterwards."""
    yield
    from robarch_cli.interrupt import STOP

    STOP.signum, STOP._defer = None, 0
