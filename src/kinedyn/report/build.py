"""Build a study's report: numbers (:mod:`.compute`), then sections (:mod:`.sections`), then files
(:mod:`.writer`).

:func:`build_report` writes, into a new folder, ``report.html`` (one offline file), ``report.md`` (with
the PNGs beside it), ``figures/`` (PNG, SVG, GIF, MP4 when ffmpeg exists) and ``data/`` (every number as
CSV and JSON). Everything is written into a temporary folder first and renamed at the end, so a crash,
Ctrl-C or SIGTERM leaves no half report, and an existing report is replaced only with ``force``.

Each section is one job (build its blocks, write its figures); the jobs run on a
:class:`concurrent.futures.Executor` when one is given or :func:`figure_workers` can make one, else here
in turn. The files are the same either way.
"""

from __future__ import annotations

import os
from contextlib import contextmanager
from pathlib import Path

from .assumptions import assumptions_box
from .compute import compute_study
from .document import Document, Section
from .sections import Inputs, build_section
from .sections.references import number_citations
from .writer import MARKER, check_report_folder, report_folder, write_files

__all__ = ["MARKER", "build_report", "figure_workers", "report_sections"]


def build_report(study, out, *, animation: bool | None = None, force: bool = False, progress=None,
                 data: dict | None = None, parallel: bool = True, executor=None) -> Path:
    """Compute the study and write its report folder ``out``. Returns the folder.

    Parameters
    ----------
    study : kinedyn.io.study.Study
    out : path
        The report folder; must not exist unless ``force``, which replaces only a report folder (or an
        empty one), atomically: never a folder with other files in it, ``.``, a folder above the current
        one or the home folder (:class:`kinedyn.io._atomic.OutputError`).
    animation : bool, optional
        Render the GIF/MP4 animations (slow part); default from the study's output options.
    progress : callable(label, i, n), optional
        Called as each section is done (``label`` is "sections").
    data : dict, optional
        The study's numbers, if already computed (:func:`~kinedyn.report.compute.compute_study`).
    parallel : bool
        Build the sections on worker processes where :func:`figure_workers` can start them.
    executor : concurrent.futures.Executor, optional
        Build the sections on this executor instead (it must be able to send the section jobs to its
        workers, as a process pool does); it is not shut down here.
    """
    out = Path(os.fspath(out))
    check_report_folder(out, force)  # before the work
    data = compute_study(study) if data is None else data  # StudyError before any file is made
    with report_folder(out, force) as tmp:
        (tmp / "figures").mkdir()
        inputs = Inputs(study=study, data=data, folder=tmp,
                        animations=study.animation if animation is None else animation)
        keys = report_sections(study)
        if executor is not None:
            sections = _build_sections(keys, inputs, executor, progress)
        else:
            with figure_workers(parallel and len(keys) > 1) as owned:
                sections = _build_sections(keys, inputs, owned, progress)
        doc = Document(study.title, _subtitle(study), sections,
                       preface=assumptions_box(data.assumptions, keys, study.angle_unit))
        if number_citations(doc):  # the works cited, numbered, and the References section that lists them
            doc.subtitle += " The methods and their sources are under References."
        write_files(tmp, doc, study, data)
    return out


def _build_sections(keys, inputs: Inputs, executor, progress) -> list[Section]:
    """Every section, in ``keys`` order: on ``executor`` (None: here, one after another).

    A section whose worker died (the pool broke) is built here instead; an error raised by a section
    is raised here, as it would be without workers.
    """
    from concurrent.futures import BrokenExecutor

    def done(i):
        if progress is not None:
            progress("sections", i, len(keys))

    if executor is None:
        built = []
        for i, key in enumerate(keys):
            built.append(build_section(key, inputs))
            done(i)
        return built
    futures = [executor.submit(build_section, key, inputs) for key in keys]
    built = []
    for i, (key, future) in enumerate(zip(keys, futures, strict=True)):
        try:
            built.append(future.result())
        except BrokenExecutor:
            built.append(build_section(key, inputs))
        done(i)
    return built


@contextmanager
def figure_workers(wanted: bool = True, workers: int = 2):
    """A process pool for the section jobs, or None where one would not help or is not safe.

    Rendering figures is most of a report's time and uses one core, so a second core halves it. The
    workers are forked (they start at once, with everything this process has imported); that is safe
    only while this process runs no other thread, so in a threaded program (a notebook kernel, a
    server) and on one core the sections are built here instead.

    On an error, Ctrl-C or SIGTERM the workers are killed and waited for (a bounded time), so none
    writes into the temporary folder after it is removed, and the pool is let go without waiting on
    it: the exception may have been raised anywhere, even inside the pool's own bookkeeping, and a
    shutdown that waits for workers it never told to stop waits forever. The workers start with
    SIGINT and SIGTERM held, so a signal cannot cut a start short and leave a worker the pool does not
    know of; in a worker Ctrl-C is ignored (a terminal sends it to the whole job: this process
    handles it) and SIGTERM ends it.
    """
    import multiprocessing
    import threading

    if (not wanted or (os.cpu_count() or 1) < 2 or threading.active_count() > 1
            or "fork" not in multiprocessing.get_all_start_methods()):
        yield None
        return
    from concurrent.futures import ProcessPoolExecutor

    from ..io._atomic import signals_held

    before = set(multiprocessing.active_children())
    pool = ProcessPoolExecutor(max_workers=workers, mp_context=multiprocessing.get_context("fork"),
                               initializer=_worker_signals)
    try:
        with signals_held():
            pool.submit(int)  # the pool forks its workers and starts its thread at the first job: now
        yield pool
        pool.shutdown(wait=True)
    except BaseException:
        with signals_held():  # a second Ctrl-C does not cut the clean-up short
            _stop_workers(pool, before)
        raise


#: Seconds to wait for a killed worker to be gone.
STOP_WAIT = 10.0


def _stop_workers(pool, before) -> None:
    """Kill the pool's workers (the processes started since ``before``), wait up to :data:`STOP_WAIT`
    for each, and shut the pool down without waiting on it."""
    import multiprocessing

    ours = [p for p in multiprocessing.active_children() if p not in before]
    for p in ours:
        p.kill()
    for p in ours:
        p.join(STOP_WAIT)
    pool.shutdown(wait=False, cancel_futures=True)


def _worker_signals() -> None:
    """A worker's signals: Ctrl-C is the parent's to handle, SIGTERM ends it at once (the parent held
    both while forking it)."""
    import signal

    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    signal.pthread_sigmask(signal.SIG_UNBLOCK, {signal.SIGINT, signal.SIGTERM})


def report_sections(study) -> list[str]:
    """The keys of the sections a study's report has, in order: the study's, without "errata" (where the
    original report differs) for any study but that report's own."""
    return [k for k in study.sections if k != "errata" or study.is_report_study]


def _subtitle(study) -> str:
    from .. import __version__
    from .sections.references import ORIGINAL_REPORT, cite

    src = study.source
    unit = study.angle_unit
    data = "" if unit == "rad" else " (the data files: SI, angles in rad)"
    head = f"Made by kinedyn {__version__} from {src}. Units: m, {unit}, s, kg, N m{data}."
    if study.is_report_study:
        return head + f" kinedyn grew from the original report, {ORIGINAL_REPORT}{cite('report')}."
    return head
