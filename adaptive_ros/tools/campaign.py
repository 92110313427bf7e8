"""
adaptive-ros-campaign: thousands of closed loops (Monte-Carlo or a grid) from a campaign file.

Writes DIR/trials.parquet (one row per trial: the drawn values and the outcome figures),
DIR/summary.json, figures (the distribution of the max error, the error against the two
quantities it depends on most, the worst trials) and DIR/worst/trial_<i>/: each worst trial
as an experiment file and its single run (run.mcap, summary.json). Chunks of trials run on
this machine's cores, or on a Dask cluster with --scheduler (or DASK_SCHEDULER_ADDRESS).
Ctrl-C or SIGTERM leaves a valid trials.parquet of the chunks finished (exit code 130).
Every chunk is also kept as it finishes (DIR/chunks/), so that even after SIGKILL
``--resume`` runs only the chunks not finished and writes the same trials.parquet as an
unbroken run.
"""

from __future__ import annotations

from concurrent.futures import as_completed as local_completed
from concurrent.futures import ProcessPoolExecutor
import json
import os
import signal
import sys
import threading
import time

import numpy as np

from adaptive_ros.batch.campaign import load_campaign
from adaptive_ros.batch.campaign import run_chunk
from adaptive_ros.batch.outcomes import all_plant_errors
from adaptive_ros.batch.outcomes import columns
from adaptive_ros.batch.outcomes import counts
from adaptive_ros.batch.outcomes import tail
from adaptive_ros.core.matrices import ConfigurationError
from adaptive_ros.inputs import BadInput
from adaptive_ros.inputs import input_file
from adaptive_ros.inputs import output_dir
from adaptive_ros.tools.cli import as_type
from adaptive_ros.tools.cli import Parser


class Progress:
    """
    Trials done, trials per second and the time left, on one line of stderr.

    Only on a terminal: a log file or a pipe gets the command's closing line alone. Trials
    taken from an earlier run (``resumed``) count as done, not in the rate.
    """

    def __init__(self, total: int, out=None):
        # stderr as it is now, not as it was at import (a test's capture replaces it)
        self.total, self.done, self.out = total, 0, sys.stderr if out is None else out
        self.ran = 0
        self.live = bool(getattr(self.out, 'isatty', lambda: False)())
        self.start = time.perf_counter()

    def add(self, n: int, resumed: bool = False) -> None:
        self.done += n
        self.ran += 0 if resumed else n
        if not self.live:
            return
        rate = self.ran / max(time.perf_counter() - self.start, 1e-9)
        left = f'{(self.total - self.done) / rate:,.0f} s left' if rate > 0 else 'resumed'
        self.out.write(f'\rcampaign: {self.done}/{self.total} trials, {rate:,.1f} trials/s, '
                       f'{left} ')
        self.out.flush()

    def close(self) -> None:
        if self.live:
            self.out.write('\n')


def fingerprint(campaign) -> str:
    """Return what identifies a campaign's trials: experiment, draws, grid, seed, bounds."""
    import hashlib
    what = repr((campaign.experiment_text, campaign.trials, campaign.seed, campaign.chunk,
                 campaign.duration, campaign.quantities, campaign.outcomes))
    return hashlib.sha256(what.encode()).hexdigest()


class ChunkFiles:
    """
    Each finished chunk as a parquet file of its own, ``DIR/chunks/chunk_<i>.parquet``.

    Written whole or not at all (a temporary file renamed), as the chunk ends, so a campaign
    killed with SIGKILL keeps every chunk it had finished. Each file carries the campaign's
    :func:`fingerprint`: ``resume`` takes the finished chunks of the same campaign and no
    other; without it an earlier run's chunks are removed first.
    """

    def __init__(self, output: str, campaign, resume: bool = False):
        self.dir = os.path.join(output, 'chunks')
        self.key = fingerprint(campaign)
        os.makedirs(self.dir, exist_ok=True)
        self.done: dict[int, dict] = {}
        for name in sorted(os.listdir(self.dir)):
            path = os.path.join(self.dir, name)
            index = self._index(name)
            if resume and index is not None and self._ours(path):
                self.done[index] = self.read(path)
            else:
                os.remove(path)

    @staticmethod
    def _index(name: str) -> int | None:
        if name.startswith('chunk_') and name.endswith('.parquet'):
            try:
                return int(name[len('chunk_'):-len('.parquet')])
            except ValueError:
                return None
        return None

    def _ours(self, path: str) -> bool:
        import pyarrow.parquet as pq
        try:
            meta = pq.read_schema(path).metadata or {}
        except Exception:                     # noqa: BLE001 - unreadable: not a finished chunk
            return False
        return meta.get(b'adaptive_ros.campaign') == self.key.encode()

    @staticmethod
    def read(path: str) -> dict:
        import pyarrow.parquet as pq
        return pq.read_table(path).to_pydict()

    def path(self, index: int) -> str:
        return os.path.join(self.dir, f'chunk_{index:06d}.parquet')

    def add(self, index: int, columns: dict) -> None:
        import pyarrow.parquet as pq
        table = _arrow(columns).replace_schema_metadata(
            {'adaptive_ros.campaign': self.key})
        held = self.path(index) + '.tmp'
        pq.write_table(table, held)
        os.replace(held, self.path(index))
        self.done[index] = columns


def _arrow(columns: dict):
    import pyarrow as pa
    return pa.table({k: (list(v) if not isinstance(v, np.ndarray) else v)
                     for k, v in columns.items()})


class OrderedTable:
    """Chunks written to a parquet file in trial order as they complete (any order)."""

    def __init__(self, path: str):
        self.path, self.writer, self.pending, self.next = path, None, {}, 0
        self.rows: list[dict] = []

    def add(self, index: int, columns: dict) -> None:
        self.pending[index] = columns
        while self.next in self.pending:
            self._write(self.pending.pop(self.next))
            self.next += 1

    def _write(self, columns: dict) -> None:
        import pyarrow.parquet as pq
        table = _arrow(columns)
        if self.writer is None:
            self.writer = pq.ParquetWriter(self.path, table.schema)
        elif table.schema != self.writer.schema:        # a resumed chunk, read back
            table = table.cast(self.writer.schema)
        self.writer.write_table(table)
        n = len(columns['trial'])
        self.rows.extend({k: columns[k][i] for k in columns} for i in range(n))

    def close(self) -> None:
        if self.writer is not None:
            self.writer.close()


def chunks(total: int, size: int) -> list[tuple[int, int]]:
    return [(a, min(a + size, total)) for a in range(0, total, size)]


def _interrupt(signum, frame):
    raise KeyboardInterrupt      # SIGTERM stops a campaign as Ctrl-C does


def _ignore_sigint() -> None:
    # Ctrl-C is the parent's to handle: it stops the campaign and closes the table
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    # and a campaign killed with SIGKILL takes its workers with it (Linux: prctl
    # PR_SET_PDEATHSIG), instead of leaving them waiting for work for ever
    try:
        import ctypes
        ctypes.CDLL(None).prctl(1, signal.SIGKILL)
    except (OSError, AttributeError):
        pass


class ChunkRunner:
    """
    Runs a campaign's chunks on this machine's processes, or on a Dask cluster.

    Connecting to ``scheduler`` (when given) happens here, so an unreachable one is a
    BadInput before any trial runs. :meth:`completed` yields the chunks as they finish;
    :meth:`close` cancels what has not started and waits for what has.
    """

    def __init__(self, campaign, workers: int, scheduler: str | None = None):
        self.campaign, self.spans = campaign, chunks(campaign.total, campaign.chunk)
        self.client = self.pool = None
        self.futures: list = []
        if scheduler:
            from dask.distributed import Client
            try:
                self.client = Client(scheduler, timeout='5s')
            except (OSError, TimeoutError, ValueError) as exc:
                raise BadInput('argument --scheduler',
                               f'a reachable Dask scheduler ({type(exc).__name__})',
                               scheduler) from None
        else:
            self.pool = ProcessPoolExecutor(max_workers=workers, initializer=_ignore_sigint)

    def completed(self, extra: dict | None = None, skip=()):
        """Yield (chunk index, columns) of every chunk as it finishes, in any order."""
        todo = [i for i in range(len(self.spans)) if i not in set(skip)]
        args = {i: (self.campaign, *self.spans[i], extra) for i in todo}
        if self.client is not None:
            from dask.distributed import as_completed
            self.futures = [self.client.submit(run_chunk, *args[i], pure=False) for i in todo]
            index = {f.key: i for i, f in zip(todo, self.futures)}
            for future in as_completed(self.futures):
                yield index[future.key], future.result()
        else:
            self.futures = [self.pool.submit(run_chunk, *args[i]) for i in todo]
            index = {f: i for i, f in zip(todo, self.futures)}
            for future in local_completed(self.futures):
                yield index[future], future.result()

    def close(self) -> None:
        if self.client is not None:
            self.client.cancel(self.futures)
            self.client.close()
        else:
            self.pool.shutdown(wait=True, cancel_futures=True)


def _numeric(values) -> np.ndarray | None:
    try:
        out = np.asarray(values, dtype=float)
    except (TypeError, ValueError):
        return None
    finite = out[np.isfinite(out)] if out.ndim == 1 else out[:0]
    return out if len(finite) and finite.max() > finite.min() else None


def summarise(campaign, rows: list[dict], wall: float, interrupted: bool) -> dict:
    """
    Return summary.json's figures of the trial ``rows``.

    ``outcomes``: how many trials were tracked, saturated and lost, and their shares
    (:mod:`adaptive_ros.batch.outcomes`, by the campaign's bounds); ``max_error``: p50, p95,
    p99, the worst and CVaR 95 % over every trial, a lost one counting as its error (+inf
    where it has none: diverged or faulted); ``max_effort`` over the trials not lost.
    """
    from scipy.stats import spearmanr
    names = [q.name for q in campaign.quantities]
    given = columns(rows, ('max_error', 'failed'))
    err = np.array(given['max_error'], dtype=float)
    every = all_plant_errors(given)
    outcome = np.array([r['outcome'] for r in rows], dtype=object)
    failed = np.array([bool(r['failed']) for r in rows])
    lost = outcome == 'lost'
    good = err[~failed & np.isfinite(err)]
    effort = np.array([r['max_effort'] for r in rows], dtype=float)[~lost]
    correlation = {}
    for name in names:
        col = _numeric([r[name] for r in rows])
        if col is not None and len(good) > 2:
            rho = spearmanr(col[~failed], err[~failed], nan_policy='omit').statistic
            correlation[name] = None if not np.isfinite(rho) else float(rho)
    # the worst: lost trials first (the earliest failure first, then the largest error),
    # then saturated ones, then tracked ones, each by the largest max error
    when = [min(v for v in (r['diverged_at_s'], r['fault_at_s']) if v == v) if r['failed']
            else np.inf for r in rows]
    rank = {'lost': 0, 'saturated': 1, 'tracked': 2}
    order = sorted(range(len(rows)), key=lambda i: (rank[outcome[i]], when[i], -err[i]))
    worst = [{'trial': int(rows[i]['trial']), 'outcome': str(outcome[i]),
              'failed': bool(failed[i]), 'max_error': float(err[i]),
              'max_effort': float(rows[i]['max_effort']),
              'values': {n: _plain(rows[i][n]) for n in names}}
             for i in order[:campaign.worst]]

    def pct(a):
        return {f'p{q}': float(np.percentile(a, q)) for q in (50, 95, 99)} | \
            {'max': float(a.max())} if len(a) else {}

    spec = campaign.outcomes
    return {'campaign': campaign.path, 'experiment': campaign.experiment_path,
            'seed': campaign.seed, 'trials': campaign.total, 'trials_done': len(rows),
            'interrupted': interrupted, 'wall_time_s': wall,
            'trials_per_s': len(rows) / wall if wall > 0 else None,
            'outcome_bounds': {'lost_error': spec.lost_error,
                               'saturated_for': spec.saturated_for,
                               'saturated_share': spec.saturated_share},
            'outcomes': counts(outcome), 'failed': int(failed.sum()),
            'max_error': tail(every), 'max_effort': pct(effort),
            'spearman_max_error': correlation, 'worst': worst}


def _plain(v):
    if isinstance(v, (np.bool_, bool)):          # a grid of switches (start_frozen)
        return bool(v)
    if isinstance(v, (np.floating, float)):
        return float(v)
    if isinstance(v, (np.integer, int)):
        return int(v)
    return [float(x) for x in v]


def plot(campaign, rows: list[dict], summary: dict, output: str) -> list[str]:
    import matplotlib
    import matplotlib.pyplot as plt
    matplotlib.use('Agg')
    out = []
    err = np.array([r['max_error'] for r in rows], dtype=float)
    failed = np.array([bool(r['failed']) for r in rows])
    good = err[~failed & (err > 0) & np.isfinite(err)]
    fig, ax = plt.subplots(figsize=(7, 4))
    if len(good):
        bins = np.logspace(np.log10(good.min()), np.log10(good.max()) + 1e-9, 40)
        ax.hist(good, bins=bins)
        ax.set_xscale('log')
        for q in (50, 95):
            ax.axvline(np.percentile(good, q), ls='--', color='k', lw=0.8)
    ax.set(xlabel='max tracking error [rad]', ylabel='trials',
           title=f'{len(rows)} trials, {int(failed.sum())} failed (diverged or faulted); '
                 'dashed: p50, p95')
    fig.tight_layout()
    out.append(os.path.join(output, 'max_error.png'))
    fig.savefig(out[-1], dpi=110)
    plt.close(fig)
    ranked = sorted(summary['spearman_max_error'].items(), key=lambda kv: -abs(kv[1] or 0))[:2]
    if ranked:
        fig, axes = plt.subplots(1, len(ranked), figsize=(6 * len(ranked), 4), squeeze=False)
        for ax, (name, rho) in zip(axes[0], ranked):
            col = _numeric([r[name] for r in rows])
            ax.scatter(col[~failed], err[~failed], s=4)
            ax.scatter(col[failed], np.full(failed.sum(), np.nanmax(good) if len(good) else 1),
                       s=12, marker='x', color='r', label='failed')
            ax.set_yscale('log')
            scaled = any(q.scale for q in campaign.quantities if q.name == name)
            ax.set(xlabel=name + (" (a factor on the file's value)" if scaled else ''),
                   ylabel='max tracking error [rad]',
                   title=f'Spearman rho = {rho:.2f}')
            if failed.any():
                ax.legend()
        fig.tight_layout()
        out.append(os.path.join(output, 'max_error_against.png'))
        fig.savefig(out[-1], dpi=110)
        plt.close(fig)
    return out


def rerun_worst(campaign, summary: dict, output: str) -> list[str]:
    """Write each worst trial as an experiment file and run it alone (run.mcap)."""
    from adaptive_ros.batch.campaign import draw
    from adaptive_ros.batch.campaign import overrides
    from adaptive_ros.batch.campaign import write_experiment
    from adaptive_ros.config import load_experiment
    from adaptive_ros.tools.sim import simulate
    exp = load_experiment(campaign.experiment_path)
    values = draw(campaign)
    paths = []
    for entry in summary['worst']:
        i = entry['trial']
        d = os.path.join(output, 'worst', f'trial_{i:06d}')
        os.makedirs(d, exist_ok=True)
        config = os.path.join(d, 'experiment.yaml')
        base = os.path.basename(campaign.experiment_path)
        write_experiment(campaign.experiment_text, overrides(campaign, exp, values, i), config,
                         f'trial {i} of {campaign.path}: {base} with its drawn values\n'
                         '(the last sections)')
        result = simulate(config, campaign.duration, d)
        entry['mcap'] = result['mcap']
        paths.append(result['mcap'])
    return paths


def run_campaign(campaign, output: str, workers=None, scheduler=None,
                 resume: bool = False) -> dict:
    """
    Run ``campaign`` into ``output`` (trials.parquet, summary.json, figures, worst/).

    Every chunk is kept in ``output/chunks/`` as it finishes (:class:`ChunkFiles`);
    ``resume`` runs only the chunks a killed or stopped run of the same campaign had not
    finished, and trials.parquet is then the same file as an unbroken run's. Return the
    summary; BadInput before anything is written if the workers cannot start.
    """
    runner = ChunkRunner(campaign, workers, scheduler)
    os.makedirs(output, exist_ok=True)
    store = ChunkFiles(output, campaign, resume)
    table = OrderedTable(os.path.join(output, 'trials.parquet'))
    progress = Progress(campaign.total)
    resumed = sorted(store.done)
    for index in resumed:
        table.add(index, store.done[index])
        progress.add(len(store.done[index]['trial']), resumed=True)
    start, interrupted = time.perf_counter(), False
    main = threading.current_thread() is threading.main_thread()
    previous = signal.signal(signal.SIGTERM, _interrupt) if main else None
    try:
        for index, cols in runner.completed(skip=resumed):
            store.add(index, cols)
            table.add(index, cols)
            progress.add(len(cols['trial']))
    except KeyboardInterrupt:
        interrupted = True
    finally:
        if main:
            signal.signal(signal.SIGTERM, previous)
        runner.close()
        table.close()
        progress.close()
    wall = time.perf_counter() - start
    summary = summarise(campaign, table.rows, wall, interrupted)
    if not interrupted and table.rows:
        summary['figures'] = plot(campaign, table.rows, summary, output)
        summary['worst_runs'] = rerun_worst(campaign, summary, output)
    summary['chunks_resumed'] = len(resumed)
    summary['rows'] = table.rows
    with open(os.path.join(output, 'summary.json'), 'w', encoding='utf-8') as fh:
        json.dump({k: v for k, v in summary.items() if k != 'rows'}, fh, indent=2)
    return summary


def main(argv=None) -> int:
    ap = Parser(prog='adaptive-ros-campaign', description=__doc__.splitlines()[1])
    ap.add_argument('campaign', type=as_type('campaign', input_file), help='campaign file (YAML)')
    ap.add_argument('--output', required=True, type=as_type('--output', output_dir),
                    help='directory for trials.parquet, summary.json, figures, worst/')
    ap.add_argument('--resume', action='store_true',
                    help='run only the chunks an earlier run of this campaign into --output '
                         'did not finish (kept in --output/chunks)')
    ap.add_cluster()
    args = ap.parse_args(argv)
    try:
        campaign = load_campaign(args.campaign)
    except (ConfigurationError, BadInput) as exc:
        return ap.fail(exc)
    try:
        summary = run_campaign(campaign, args.output, args.workers, args.scheduler,
                               args.resume)
    except BadInput as exc:          # before the table is made: nothing written
        return ap.fail(exc)
    tail_ = summary['max_error']
    p50, p95, worst = (tail_.get(k, float('nan')) for k in ('p50', 'p95', 'max'))
    wall, interrupted, o = summary['wall_time_s'], summary['interrupted'], summary['outcomes']
    print(f"{summary['trials_done']} of {campaign.total} trials in {wall:.1f} s "
          f"({summary['trials_per_s'] or 0:,.0f} trials/s): {o['tracked']} tracked, "
          f"{o['saturated']} saturated, {o['lost']} lost; max error over all trials p50 "
          f'{p50:.3g}, p95 {p95:.3g}, worst {worst:.3g} -> {args.output}')
    return 130 if interrupted else 0


if __name__ == '__main__':
    sys.exit(main())
