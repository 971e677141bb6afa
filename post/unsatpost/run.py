"""The main job (``make run``): the paper's study on a small embedded case.

Build (by make), then, each case in its own directory under the output
directory (a finished case is skipped when the job is run again):

1. ``specimen``: a small specimen of the scaled grading
   (``inputs/prepare_specimen.in``: layers, e_max, seating and 60 Hz
   vibration);
2. ``swcc``: the wetting series on it (``inputs/swcc_series.in``, 14 neck
   ratios from 0.02 to 0.98);
3. ``mr_SrXX``: the Mr test (``inputs/mr_test.in``) at each saturation,
   27.6 kPa confining, conditioning and T307 sequences 6, 8 and 10
   (deviator 13.8, 41.4, 68.9 kPa);
4. ``swcc_exact`` and ``mr_SrXX_exact``: the wetting series and the Mr
   test at Sr 40 % again with exact (Young-Laplace) bridges instead of the
   paper's toroidal ones (``young_laplace on``, the shipped table;
   ``docs/model.md`` Sec. 9), for the report's side-by-side comparison;

then :func:`unsatpost.report.build_report` writes ``report.md`` with every
figure, the CSV tables and ``summary.json``.

The default case is sized to finish in well under 20 minutes on 2 cores
(``docs/main_job.md`` has the measured times); every parameter can be
changed through :class:`MainJob`.
"""
from __future__ import annotations

import json
import math
import sys
import time
from dataclasses import asdict, dataclass, field
from functools import partial
from pathlib import Path
from typing import Dict, List, Optional, Tuple

from .bridge_models import EXACT_SUFFIX, exact_case  # the exact-bridge cases' directories: swcc_exact, mr_Sr40_exact
from .locate import executable, inputs_dir
from .pipeline import Case, run_cases


# the contact laws of inputs/contact_law.in (docs/contact_law.md)
CONTACT_LAWS = ("pfc", "hertz")
# the exact-bridge wetting series' neck ratios: the toroidal series' (inputs/swcc_series.in) from 0.2 to 0.8,
# those whose bridges the shipped table (V/R2^3 1e-8 to 1.5) holds on the main job's specimen: above 0.85 the
# largest are larger, below 0.2 a neck just wider than the circle where two overlapping grains intersect holds
# less (N 0.15: 1.9e-9; docs/model.md Sec. 9)
EXACT_NMAX = 0.85
EXACT_DEFAULT_SR = 0.40  # the exact-bridge Mr case's saturation by default (the paper's Sec. 4 middle level)
EXACT_NECK_RATIOS = "0.2 0.3 0.4 0.5 0.6 0.7 0.8"


@dataclass
class MainJob:
    """Parameters of the main job (SI units; Sr as fractions).

    The defaults are the embedded small case: an 8 mm x 8 mm specimen of the
    scaled grading (about 600 particles), the paper's six saturations and
    three deviator stresses, five cycles each with Mr read at the fifth (the
    paper's Sec. 4), pulses at ``ts`` = 0.04 (t_load 4 ms, where sequence
    8's Mr agrees with twice and four times slower pulses within 1 %,
    docs/rig.md Sec. 9) with a 0.4 s rest (T307's is 0.9 s; before the time
    scale), history every 10 steps.  The inertial number is reported (up to
    1e-2: not quasi-static by that criterion).  ``make study`` is the
    paper-scale case.
    """

    D: float = 8e-3                 # specimen diameter [m]
    H: float = 8e-3                 # mould fill height [m]
    grading: str = "scaled.in"      # in inputs/grading/
    vib_max: int = 3                # vibration cycles at most
    saturations: Tuple[float, ...] = (0.01, 0.05, 0.10, 0.40, 0.70, 0.99)  # the paper's (Sec. 4), summed Sr
    seqs: str = "6 8 10"            # T307 sequences (13.8, 41.4, 68.9 kPa deviator)
    cycles: int = 5                 # cycles per sequence (the paper's five; Mr at the fifth)
    cond: int = 1                   # conditioning cycles
    ts: float = 0.04                # time scale of the T307 pulse (t_load = 0.1 ts): Mr converged (docs/rig.md Sec. 9) [-]
    t_rest: float = 0.4             # rest after each pulse, before the time scale (T307: 0.9) [s]
    P: float = 27.6e3               # confining pressure [Pa]
    hist: int = 10                  # history every this many steps (about 220 points per 4 ms pulse)
    restart_every: int = 1          # Mr cases: a restart file every this many cycle periods (0: none)
    extra: Dict[str, Dict[str, str]] = field(default_factory=dict)  # per-case extra -var values
    mr_extra: Dict[str, str] = field(default_factory=dict)           # extra -var values of every Mr case
    prep_scale: float = 1.0         # specimen prepared at this length scale, then scaled back [-] (below)
    contact: str = "pfc"            # contact law of the specimen and Mr decks: pfc (the paper's) or hertz
    # an existing specimen (a data file of inputs/prepare_specimen.in, plain or .gz, its .json beside it)
    # that the specimen case copies instead of preparing one ("": prepare; relative to the working directory,
    # or to the job file's directory in a job file, load_job)
    specimen_file: str = ""
    # exact (Young-Laplace) bridges beside the toroidal ones (young_laplace on, the shipped table): the
    # wetting series at these neck ratios ("": none; up to 0.85, where the table's V/R2^3 = 1.5 ends)
    # and the Mr test at these saturations (fractions, each one of the job's; (): none; None: 0.40 if the
    # job runs it, else none)
    exact_swcc: str = EXACT_NECK_RATIOS
    exact_saturations: Optional[Tuple[float, ...]] = None

    def exact_mr_saturations(self) -> Tuple[float, ...]:
        """The saturations of the exact-bridge Mr cases (``exact_saturations``; by default Sr 40 %, if run)."""
        if self.exact_saturations is None:
            return tuple(s for s in self.saturations if s == EXACT_DEFAULT_SR)
        return self.exact_saturations

    def cases(self) -> List[Case]:
        """The cases of the job, in order: specimen, swcc, one Mr case per
        saturation, then the exact-bridge ones (``swcc_exact``, one
        ``mr_SrXX_exact`` per ``exact_saturations``).

        With ``prep_scale`` s != 1 the specimen is compacted at s times its
        size -- grading (from the CSV beside ``grading``), D and H times s;
        the ``extra["specimen"]`` values go to the deck as given, i.e. at
        that scale -- and the packing is then scaled by 1/s
        (:func:`prepare_scaled_back`): the same packing at the job's size,
        compacted with an s times longer time step (docs/rig.md Sec. 8).
        """
        if not self.prep_scale > 0:
            raise ValueError(f"prep_scale must be > 0, got {self.prep_scale}")
        if self.contact not in CONTACT_LAWS:
            raise ValueError(f"contact must be one of {', '.join(CONTACT_LAWS)}, got {self.contact!r}")
        inputs = inputs_dir()
        spec = "specimen"
        s = self.prep_scale
        grading = str(inputs / "grading" / self.grading)
        before = after = None
        if s != 1.0:
            csv = (inputs / "grading" / self.grading).with_suffix(".csv")
            grading = PREP_GRADING
            before = partial(write_prep_grading, csv, s)
            after = partial(prepare_scaled_back, factor=1.0 / s)
        if self.specimen_file:
            cs = [Case(spec, None, before=partial(copy_specimen, Path(self.specimen_file).resolve()))]
        else:
            cs = [Case(spec, inputs / "prepare_specimen.in",
                       {"grading": grading, "D": f"{self.D * s:g}", "H": f"{self.H * s:g}",
                        "vib_max": str(self.vib_max), "vib_win": str(self.vib_max), "contact": self.contact},
                       chunks=0, ranks=1,
                       before=before, after=after)]
        cs.append(Case("swcc", inputs / "swcc_series.in",
                       {"fromspecimen": "1", "specimen": f"../{spec}/specimen.data", "D": f"{self.D:g}",
                        "overlap": "64", "bonds": "1"}, chunks=15))  # run 0 + one per N (14)
        nseq = len(self.seqs.split())
        t_rest = float(self.mr_extra.get("t_rest", self.t_rest))  # before the time scale [s]
        hold = float(self.mr_extra.get("hold", t_rest)) / (0.1 + t_rest)  # in cycle periods
        for sr in self.saturations:
            cs.append(Case(mr_case_name(sr), inputs / "mr_test.in",
                           {"specimen": f"../{spec}/specimen.data", "D": f"{self.D:g}", "Sr": f"{sr:g}",
                            "seqs": self.seqs, "cycles": str(self.cycles), "cond": str(self.cond),
                            "ts": f"{self.ts:g}", "P": f"{self.P:g}", "hist": str(self.hist),
                            "t_ramp": f"{0.5 * self.ts:g}", "restart_every": str(self.restart_every),
                            "contact": self.contact, "t_rest": f"{t_rest:g}"},
                           chunks=mr_runs(self.cond, nseq, self.cycles, hold), done_text="MR_TEST_",
                           restarts=self.restart_every > 0))
        exact = {"yl": "1", "Nmax": f"{EXACT_NMAX:g}"}
        if self.exact_swcc:
            if max(float(n) for n in self.exact_swcc.split()) > EXACT_NMAX:
                raise ValueError(f"exact_swcc: neck ratios up to {EXACT_NMAX:g} (the shipped table's largest bridges), "
                                 f"got {self.exact_swcc!r}")
            swcc = cs[1]
            cs.append(Case(exact_case(swcc.name), swcc.deck, dict(swcc.variables, Nlist=self.exact_swcc, **exact),
                           chunks=1 + len(self.exact_swcc.split())))
        for sr in self.exact_mr_saturations():
            if sr not in self.saturations:
                raise ValueError(f"exact_saturations: {sr:g} is not one of the saturations {self.saturations}")
            mr = next(c for c in cs if c.name == mr_case_name(sr))
            cs.append(Case(exact_case(mr.name), mr.deck, dict(mr.variables), chunks=mr.chunks,
                           done_text=mr.done_text, restarts=mr.restarts))
        for c in cs:
            if c.name.startswith("mr_"):
                c.variables.update(self.mr_extra)
                if c.name.endswith(EXACT_SUFFIX):  # after mr_extra: the exact bridges' neck limit holds
                    c.variables.update(exact)
            c.variables.update(self.extra.get(c.name, {}))
        return cs


PREP_GRADING = "grading_prep.in"  # the specimen case's grading include at the preparation scale


def write_prep_grading(csv: Path, scale: float, case_dir: Path) -> None:
    """Write the grading include of ``csv`` scaled by ``scale`` to ``case_dir/PREP_GRADING``.

    Raises
    ------
    FileNotFoundError
        If the grading CSV (beside the job's grading include) is missing.
    """
    from .grading import read_grading, write_liggghts_include

    write_liggghts_include(read_grading(csv).scaled(scale), case_dir / PREP_GRADING, source=csv.name)


def copy_specimen(src: Path, case_dir: Path) -> None:
    """The specimen case of a job with ``specimen_file``: copy ``src`` (a
    data file of ``inputs/prepare_specimen.in``, plain or gzipped) to
    ``case_dir/specimen.data`` and the ``.json`` beside it (same name
    without ``.data``/``.data.gz``; its void ratio, sizes and counts, which
    the report reads) to ``specimen.json``.

    Raises
    ------
    ValueError
        If ``src`` does not end in ``.data`` or ``.data.gz``.
    FileNotFoundError
        If ``src`` or its ``.json`` is missing (the shipped specimen:
        ``make specimens`` unpacks it into build/specimens/).
    """
    import gzip
    import shutil

    name = src.name
    stem = name[:-len(".data.gz")] if name.endswith(".data.gz") else name[:-len(".data")] \
        if name.endswith(".data") else None
    if stem is None:
        raise ValueError(f"specimen_file: expected a .data or .data.gz file, got {src}")
    meta = src.with_name(stem + ".json")
    for f in (src, meta):
        if not f.is_file():
            raise FileNotFoundError(f"specimen_file: {f} not found (the shipped specimen: 'make specimens')")
    if name.endswith(".gz"):
        with gzip.open(src, "rb") as fi, open(case_dir / "specimen.data", "wb") as fo:
            shutil.copyfileobj(fi, fo)
    else:
        shutil.copyfile(src, case_dir / "specimen.data")
    shutil.copyfile(meta, case_dir / "specimen.json")


def prepare_scaled_back(case_dir: Path, factor: float) -> None:
    """Turn a specimen compacted at a larger scale into the job's specimen.

    The deck's ``specimen.data`` / ``.json`` / ``.restart`` are renamed
    ``specimen_prep.*`` (kept: the packing at the preparation scale), and
    ``specimen.data`` / ``.json`` are written scaled by ``factor``
    (:func:`unsatpost.specimen.scale_data`, :func:`~unsatpost.specimen.scale_specimen_json`):
    what the later cases read.  ``compaction.txt`` (void ratios) holds for both.
    """
    from .specimen import scale_data, scale_specimen_json

    for ext in (".data", ".json", ".restart"):
        f = case_dir / f"specimen{ext}"
        if f.exists():
            f.replace(case_dir / f"specimen_prep{ext}")
    scale_data(case_dir / "specimen_prep.data", case_dir / "specimen.data", factor)
    scale_specimen_json(case_dir / "specimen_prep.json", case_dir / "specimen.json", factor)


def mr_runs(cond: int, nseq: int, cycles: int, hold: float = 0.9) -> int:
    """LIGGGHTS runs of one ``inputs/mr_test.in`` case, for the progress estimate.

    The deck runs its programmes in chunks of one cycle period after a
    ``run 0``; a programme is, per sequence, a hold of ``hold`` periods
    (``fix servo/haversine``: by default hold = t_rest = 0.9 of the T307
    period of 0.1 + 0.9) and its cycles.  Plus the deck's first ``run 0`` (reading the specimen).
    """
    runs = 1 + 1 + int(math.ceil(nseq * (hold + cycles) - 1e-9))
    if cond:
        runs += 1 + int(math.ceil(hold + cond - 1e-9))
    return runs


#: the job a results directory was run with (main_run writes it, the report reads it)
JOB_RECORD = "job.json"


def recorded_job(out: Path) -> Optional[Dict[str, object]]:
    """The job ``out`` was run with (its ``job.json``, as :func:`main_run`
    wrote it), or None for a directory without one.

    Raises
    ------
    MalformedFileError
        If ``job.json`` is not a JSON object (naming the file and the line).
    """
    from .readers import MalformedFileError

    f = out / JOB_RECORD
    if not f.exists():
        return None
    try:
        d = json.loads(f.read_text())
    except json.JSONDecodeError as exc:
        raise MalformedFileError(f, exc.lineno, f"not JSON: {exc.msg}") from None
    if not isinstance(d, dict):
        raise MalformedFileError(f, 1, "not a JSON object (the job's fields)")
    return d


def mr_case_name(sr: float) -> str:
    """Directory of the Mr case at saturation sr (fraction): ``mr_Sr05`` etc."""
    return f"mr_Sr{100 * sr:02.0f}"


def main_run(np_ranks: int, out: Path, lmp: Optional[Path] = None, job: Optional[MainJob] = None) -> Dict[str, object]:
    """Run (or resume) the main job in ``out`` and write its report; returns the summary."""
    from .report import build_report

    lmp = executable("lmp_unsat", lmp)
    job = job or MainJob()
    out.mkdir(parents=True, exist_ok=True)
    # the job as run, for a later 'unsatpost report' of this directory (recorded_job)
    (out / JOB_RECORD).write_text(json.dumps(asdict(job), indent=1) + "\n")
    cases = job.cases()
    print(f"LIGGGHTS-Unsat main job: {len(cases)} cases, {np_ranks} MPI ranks -> {out}/", flush=True)
    t0 = time.time()
    walls = run_cases(lmp, cases, out, np_ranks)
    print(f"  cases done in {time.time() - t0:.0f} s; post-processing", flush=True)
    meta = {"mpi_ranks": np_ranks, "wall_seconds": round(sum(walls.values()), 1), "case_wall_seconds": walls,
            "job": asdict(job)}
    summary = build_report(out, [mr_case_name(s) for s in job.saturations], meta, confining_kpa=job.P / 1e3,
                           exact_swcc_case=exact_case("swcc") if job.exact_swcc else None,
                           exact_mr_cases=[exact_case(mr_case_name(s)) for s in job.exact_mr_saturations()])
    print(f"  wrote {out}/report.md, summary.json, CSV tables and figures "
          f"({summary['particles']} particles, water conservation error {summary['water_conservation_rel_error']:.1e})")
    return summary


# wet bonds one grain may hold in the study (unsatMaxBondsPerParticle): a
# coarse grain of the gap grading (1.867 mm) among the 0.325 mm fines has
# more than the decks' default 96 within the formation gap (wetting the
# shipped 20,000-grain specimen to Sr 10 % stops there; the bench's cycle
# row runs it with 160)
STUDY_MAX_BONDS = 200


def study_job() -> MainJob:
    """The paper-scale study (``make study``): the paper's grading stand-in
    (gap-graded, inputs/grading/paper_gap.in) in the paper's 10 mm x 20 mm
    specimen (about 20,000 grains), the paper's saturations, T307 sequences
    6, 8, 10 with five cycles each after five conditioning cycles, pulses at
    ts = 0.1 (quasi-static).  The specimen is compacted at three times its
    size and scaled back (``prep_scale`` 3: a 30 mm x 60 mm mould, 0.97 and
    5.6 mm grains, friction 0 and 0.5 mm amplitude during the vibration --
    0.167 mm, ASTM D4253's, at the paper's size -- with e read every 0.02
    periods so that the collapse stops at e = 0.36), the recipe measured in
    docs/rig.md Sec. 8.  Hours per case on a workstation: meant for a
    cluster (``make study SLURM=1``)."""
    return MainJob(D=10e-3, H=20e-3, grading="paper_gap.in", vib_max=30, prep_scale=3.0, exact_swcc="",
                   exact_saturations=(),
                   saturations=(0.01, 0.05, 0.10, 0.40, 0.70, 0.99), cycles=5, cond=5, ts=0.1, t_rest=0.9,
                   hist=200,
                   extra={"specimen": {"mu_vib": "0", "amp": "0.5e-3", "ke_tol": "1e-5", "e_step": "0.02"},
                          "swcc": {"range": "1.3", "maxbonds": str(STUDY_MAX_BONDS)}},
                   mr_extra={"range": "1.3", "Nmax": "0.98", "maxbonds": str(STUDY_MAX_BONDS)})


def slurm_script(job: MainJob, out: Path, np_ranks: int, job_file: Path, lmp: Optional[Path] = None) -> Path:
    """Write ``out/study.sbatch`` (a job array: task 0 prepares the specimen,
    tasks 1..n run the other cases, each waiting for task 0) and
    ``out/submit.sh`` that submits it; returns the script's path.  Each task
    runs ``unsatpost case K`` with ``np_ranks`` MPI ranks; finished cases are
    skipped, so resubmitting resumes the study."""
    out.mkdir(parents=True, exist_ok=True)
    n = len(job.cases())
    # the CLI of the environment that writes the script, else the module through its Python
    own = Path(sys.executable).parent / "unsatpost"
    py = str(own) if own.is_file() else f"{sys.executable} -m unsatpost.cli"
    lmp = executable("lmp_unsat", lmp)
    sb = out / "study.sbatch"
    sb.write_text(f"""#!/bin/bash
#SBATCH --job-name=unsat-study
#SBATCH --ntasks={np_ranks}
#SBATCH --time=48:00:00
#SBATCH --output={out.resolve()}/slurm-%A_%a.out
# LIGGGHTS-Unsat study: task K runs case K of {n} (0: the specimen; the
# others read it).  Written by 'make study SLURM=1'; submit with submit.sh.
set -euo pipefail
cd {out.resolve()}
{py} case $SLURM_ARRAY_TASK_ID --np {np_ranks} --out {out.resolve()} --job {job_file.resolve()} --lmp {lmp}
""")
    sub = out / "submit.sh"
    sub.write_text(f"""#!/bin/bash
# submit the specimen (task 0), then the other cases once it finished
set -euo pipefail
first=$(sbatch --parsable --array=0 {sb.resolve()})
sbatch --dependency=afterok:${{first}} --array=1-{n - 1} {sb.resolve()}
""")
    sub.chmod(0o755)
    return sb


def load_job(path: Path) -> MainJob:
    """A :class:`MainJob` from a JSON file of its fields (unknown keys are an
    error); a relative ``specimen_file`` is relative to the JSON file's directory."""
    d = json.loads(Path(path).read_text())
    for k in ("saturations", "exact_saturations"):
        if d.get(k) is not None:
            d[k] = tuple(float(s) for s in d[k])
    if d.get("specimen_file") and not Path(d["specimen_file"]).is_absolute():
        d["specimen_file"] = str((Path(path).parent / d["specimen_file"]).resolve())
    return MainJob(**d)
