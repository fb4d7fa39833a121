"""Every job's log: the exception and its traceback go into the rule's ``log:`` file."""

from __future__ import annotations

import logging
from contextlib import contextmanager

log = logging.getLogger("pilesim")


@contextmanager
def logged(path: str | None):
    """Log to the job's log file; an exception leaves its traceback there before it propagates
    (on a cluster the log is the only place a failure can be read)."""
    setup_logging(path)
    try:
        yield
    except BaseException:
        log.exception("the job failed")
        logging.shutdown()
        raise


def setup_logging(path: str | None) -> None:
    handlers = [logging.FileHandler(path, mode="w")] if path else [logging.StreamHandler()]
    logging.basicConfig(level=logging.INFO, format="%(asctime)s %(message)s", handlers=handlers, force=True)
    logging.captureWarnings(True)
