//! A sweep's native parts, for `goma.sweep` (the Python package drives it: reads the grid file,
//! shards the cells' episodes, runs the shards on threads or Ray, shows progress): the grid's
//! cells (`sweep_cells`), one shard run anywhere (`run_shard`), and the sweep's folder
//! (`SweepFolder`), all delegating to `goma_envs::experiment::sweep`.

use std::path::PathBuf;

use goma_envs::experiment::eval::{EpisodeKey, EpisodeRecord};
use goma_envs::experiment::sweep::{Cell, CellDir, Grid, SweepDir};
use pyo3::prelude::*;

use crate::convert::{checked, from_json, to_json};
use crate::errors::{guarded, PyGomaError, SettingsError};
use crate::interrupt;
use crate::shared::Shared;

/// Add the functions and the class to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(sweep_cells, m)?)?;
    m.add_function(wrap_pyfunction!(run_shard, m)?)?;
    m.add_class::<SweepFolder>()?;
    Ok(())
}

/// A cell as Python gives it back (a dict of `sweep_cells`).
fn cell_of(cell: &Bound<'_, PyAny>) -> PyResult<Cell> {
    serde_json::from_value(to_json(cell)?).map_err(|e| SettingsError::new_err(format!("cell: {e}")))
}

/// The cells of `grid` (a dict: a grid file's document) as dicts, every name, value and
/// scenario source checked (relative scenario paths are taken from `base`).
#[pyfunction]
#[pyo3(signature = (grid, base = None))]
fn sweep_cells(py: Python<'_>, grid: &Bound<'_, PyAny>, base: Option<PathBuf>) -> PyResult<Py<PyAny>> {
    guarded(|| {
        let grid = Grid::from_json(&to_json(grid)?).map_err(PyGomaError::sweep)?;
        let cells = py.detach(|| grid.cells(base.as_deref())).map_err(PyGomaError::sweep)?;
        from_json(py, &serde_json::json!(cells))
    })
}

/// Run `episodes` (`(scenario, method, run)` each) of `cell` on `jobs` threads and return their
/// records as the lines of `episodes.jsonl` (without the newline), in that order: a shard,
/// run anywhere with the same result. Ctrl-C raises `KeyboardInterrupt` at once; the shard runs
/// on in the background and its records are dropped.
#[pyfunction]
#[pyo3(signature = (cell, episodes, *, jobs = 1))]
fn run_shard(py: Python<'_>, cell: &Bound<'_, PyAny>, episodes: Vec<EpisodeKey>, jobs: i128) -> PyResult<Vec<String>> {
    guarded(|| {
        let cell = cell_of(cell)?;
        let jobs = checked("jobs", jobs, goma_envs::experiment::settings::jobs)?;
        let records = interrupt::abandonable(py, move || {
            let pool = rayon::ThreadPoolBuilder::new().num_threads(jobs).build();
            pool.map_err(|e| e.to_string()).map(|p| p.install(|| cell.run(&episodes)))
        })?
        .map_err(|e| crate::errors::GomaError::new_err(format!("cannot start worker threads: {e}")))?
        .map_err(PyGomaError::sweep)?;
        Ok(records.iter().map(|r| serde_json::to_string(r).unwrap_or_default()).collect())
    })
}

/// A sweep's results folder, claimed for this object's life: its cells opened one by one (what
/// they still need), shards' records appended, each cell finished into the folder `goma eval
/// --out` writes, and the grid table at the end.
#[pyclass(module = "goma._goma", frozen)]
struct SweepFolder {
    /// `None` once closed.
    state: Shared<Option<Folder>>,
}

/// The folder of an open `SweepFolder`.
fn open(state: &mut Option<Folder>) -> PyResult<&mut Folder> {
    state.as_mut().ok_or_else(|| crate::errors::GomaError::new_err("this SweepFolder is closed"))
}

struct Folder {
    dir: SweepDir,
    cells: Vec<Cell>,
    open: Vec<Option<CellDir>>,
    summaries: Vec<Option<serde_json::Value>>,
}

impl Folder {
    fn cell(&mut self, index: usize) -> PyResult<&mut CellDir> {
        let n = self.cells.len();
        let slot = self
            .open
            .get_mut(index)
            .ok_or_else(|| SettingsError::new_err(format!("cell {index}: the sweep has {n} cells")))?;
        if slot.is_none() {
            *slot = Some(self.dir.cell(&self.cells[index]).map_err(PyGomaError::sweep)?);
        }
        Ok(slot.as_mut().expect("opened above"))
    }
}

#[pymethods]
impl SweepFolder {
    /// Claim `out` for a sweep of `cells` (of `grid`, the document as given): new, or the same
    /// sweep resumed; `force` starts afresh in any folder.
    #[new]
    #[pyo3(signature = (out, grid, cells, *, force = false))]
    fn new(out: PathBuf, grid: &Bound<'_, PyAny>, cells: Vec<Bound<'_, PyAny>>, force: bool) -> PyResult<Self> {
        guarded(|| {
            let cells: Vec<Cell> = cells.iter().map(cell_of).collect::<PyResult<_>>()?;
            let dir = SweepDir::open(&out, &to_json(grid)?, &cells, force).map_err(PyGomaError::sweep)?;
            let (open, summaries) = (cells.iter().map(|_| None).collect(), vec![None; cells.len()]);
            Ok(Self { state: Shared::new("SweepFolder", Some(Folder { dir, cells, open, summaries })) })
        })
    }

    /// Open cell `index`: `{"episodes": every (scenario, method, run) it runs, in order,
    /// "pending": those not run yet, "complete": whether its folder already holds its results,
    /// "label": how the grid table names it}`.
    fn open_cell(&self, py: Python<'_>, index: usize) -> PyResult<Py<PyAny>> {
        guarded(|| {
            let mut state = self.state.write()?;
            let folder = open(&mut state)?;
            let label = folder.cells.get(index).map(Cell::label);
            let cell = folder.cell(index)?;
            let doc = serde_json::json!({
                "episodes": cell.episodes(), "pending": cell.pending(), "complete": cell.is_complete(), "label": label,
            });
            from_json(py, &doc)
        })
    }

    /// Append a shard's records (lines of `episodes.jsonl`) to cell `index`'s journal; those
    /// already there are not written again. Returns how many were new.
    fn append(&self, index: usize, lines: Vec<String>) -> PyResult<usize> {
        guarded(|| {
            let records: Vec<EpisodeRecord> = lines
                .iter()
                .enumerate()
                .map(|(k, l)| {
                    serde_json::from_str(l).map_err(|e| {
                        SettingsError::new_err(format!("record {k} of the shard is not an episode record: {e}"))
                    })
                })
                .collect::<PyResult<_>>()?;
            let mut state = self.state.write()?;
            Ok(open(&mut state)?.cell(index)?.append(records).map_err(PyGomaError::sweep)?)
        })
    }

    /// Finish cell `index` (every episode in): its folder written as `goma eval --out` writes
    /// it; returns its `summary.json` text.
    fn finish_cell(&self, index: usize) -> PyResult<String> {
        guarded(|| {
            let mut guard = self.state.write()?;
            let state = open(&mut guard)?;
            let summary = state.cell(index)?.finish().map_err(PyGomaError::sweep)?;
            let text = serde_json::to_string_pretty(&summary).unwrap_or_default();
            state.summaries[index] = Some(summary);
            state.open[index] = None;
            Ok(text)
        })
    }

    /// Write `grid.json` and `grid.md` of the finished cells (and mark `sweep.json` complete
    /// when every cell is); returns the grid table as text.
    fn finish(&self) -> PyResult<String> {
        guarded(|| {
            let guard = self.state.read()?;
            let state =
                guard.as_ref().ok_or_else(|| crate::errors::GomaError::new_err("this SweepFolder is closed"))?;
            let done: Vec<(Cell, serde_json::Value)> = state
                .cells
                .iter()
                .zip(&state.summaries)
                .filter_map(|(c, s)| s.clone().map(|s| (c.clone(), s)))
                .collect();
            let all = done.len() == state.cells.len();
            Ok(state.dir.finish(&done, all).map_err(PyGomaError::sweep)?)
        })
    }

    /// Release the folder (its lock): other runs may write into it then. Idempotent.
    fn close(&self) -> PyResult<()> {
        guarded(|| {
            *self.state.write()? = None;
            Ok(())
        })
    }
}
