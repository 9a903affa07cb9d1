//! The experiment grid: which runs a study has, in which order, with which seeds.
//!
//! Run indices are fixed by the grid alone: planner (slowest), historical scenario, UAV count,
//! replicate (fastest), each in the order given on the command line. Index `i` therefore always
//! names the same run, whatever the shard, the thread count or the order runs finished in.
//!
//! Seeds ([`Seeding`]): by default `paired`, the seed of a run is `run_seed(seed, replicate)`, so
//! replicate `r` of every cell sees the same true fire (common random numbers: the comparisons
//! across UAV counts, historical scenarios and estimators are paired, which removes most of the
//! fire-to-fire variance from the differences the paper's claims are about). `independent`
//! uses `run_seed(seed, index)`: every run its own fire. Either way a run's seed is a function
//! of `--seed` and the run's index only.

use crate::mission::Historical;
use crate::study::arm::Arm;
use crate::study::seeds::run_seed;
use serde::{Deserialize, Serialize};

/// How run seeds are derived from the study seed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "lowercase")]
pub enum Seeding {
    /// `run_seed(seed, replicate)`: the same fires in every cell (common random numbers).
    Paired,
    /// `run_seed(seed, index)`: a different fire for every run.
    Independent,
}

impl Seeding {
    pub fn name(self) -> &'static str {
        match self {
            Self::Paired => "paired",
            Self::Independent => "independent",
        }
    }
}

/// The grid of a study.
#[derive(Debug, Clone, PartialEq)]
pub struct StudyPlan {
    pub planners: Vec<Arm>,
    pub historical: Vec<Historical>,
    pub uavs: Vec<usize>,
    /// Runs (replicates) per cell.
    pub runs: usize,
    pub seed: u64,
    pub seeding: Seeding,
    /// Simulated minutes per run.
    pub minutes: f64,
}

/// One run of the grid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunSpec {
    pub index: usize,
    pub planner: Arm,
    pub historical: Historical,
    pub uavs: usize,
    pub replicate: usize,
    pub seed: u64,
}

/// One cell of the grid (all its replicates).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Cell {
    pub planner: Arm,
    pub historical: Historical,
    pub uavs: usize,
}

impl StudyPlan {
    /// Number of cells (planner × historical × UAV count).
    pub fn cell_count(&self) -> usize {
        self.planners.len() * self.historical.len() * self.uavs.len()
    }

    /// Number of runs in the whole study.
    pub fn total_runs(&self) -> usize {
        self.cell_count() * self.runs
    }

    /// Cells in index order.
    pub fn cells(&self) -> Vec<Cell> {
        let mut out = Vec::with_capacity(self.cell_count());
        for &planner in &self.planners {
            for &historical in &self.historical {
                for &uavs in &self.uavs {
                    out.push(Cell { planner, historical, uavs });
                }
            }
        }
        out
    }

    /// Run `index` (must be < `total_runs()`).
    ///
    /// ```
    /// use firefront::mission::{Historical, PlannerKind};
    /// use firefront::study::arm::Arm;
    /// use firefront::study::plan::{Seeding, StudyPlan};
    /// let plan = StudyPlan {
    ///     planners: vec![Arm::sws(PlannerKind::Paper)],
    ///     historical: vec![Historical::A, Historical::C],
    ///     uavs: vec![1, 3],
    ///     runs: 2,
    ///     seed: 9,
    ///     seeding: Seeding::Paired,
    ///     minutes: 20.0,
    /// };
    /// let r = plan.run(5); // cells (A,1) (A,3) (C,1) (C,3), 2 runs each
    /// assert_eq!((r.historical, r.uavs, r.replicate), (Historical::C, 1, 1));
    /// assert_eq!(r.seed, plan.run(1).seed); // paired: same replicate, same fire
    /// ```
    pub fn run(&self, index: usize) -> RunSpec {
        let replicate = index % self.runs;
        let cell = index / self.runs;
        let u = cell % self.uavs.len();
        let h = (cell / self.uavs.len()) % self.historical.len();
        let p = cell / (self.uavs.len() * self.historical.len());
        let stream = match self.seeding {
            Seeding::Paired => replicate as u64,
            Seeding::Independent => index as u64,
        };
        RunSpec {
            index,
            planner: self.planners[p],
            historical: self.historical[h],
            uavs: self.uavs[u],
            replicate,
            seed: run_seed(self.seed, stream),
        }
    }

    /// Position of a cell in [`cells`](Self::cells).
    pub fn cell_of(&self, index: usize) -> usize {
        index / self.runs
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mission::PlannerKind;

    fn plan(seeding: Seeding) -> StudyPlan {
        StudyPlan {
            planners: vec![Arm::sws(PlannerKind::Paper), Arm::sws(PlannerKind::Circulate)],
            historical: vec![Historical::A, Historical::B, Historical::C],
            uavs: vec![1, 2, 3, 4, 5],
            runs: 4,
            seed: 42,
            seeding,
            minutes: 120.0,
        }
    }

    #[test]
    fn index_order_follows_the_grid() {
        let p = plan(Seeding::Paired);
        assert_eq!(p.total_runs(), 2 * 3 * 5 * 4);
        let cells = p.cells();
        for i in 0..p.total_runs() {
            let r = p.run(i);
            let c = cells[p.cell_of(i)];
            assert_eq!((r.planner, r.historical, r.uavs), (c.planner, c.historical, c.uavs));
            assert_eq!(r.replicate, i % 4);
        }
        assert_eq!(p.run(4).uavs, 2);
        assert_eq!(p.run(20).historical, Historical::B);
        assert_eq!(p.run(60).planner, Arm::sws(PlannerKind::Circulate));
    }

    #[test]
    fn seeding_modes() {
        let p = plan(Seeding::Paired);
        assert_eq!(p.run(1).seed, p.run(61).seed);
        assert_ne!(p.run(1).seed, p.run(2).seed);
        let q = plan(Seeding::Independent);
        let mut seeds: Vec<u64> = (0..q.total_runs()).map(|i| q.run(i).seed).collect();
        seeds.sort_unstable();
        seeds.dedup();
        assert_eq!(seeds.len(), q.total_runs());
    }
}
