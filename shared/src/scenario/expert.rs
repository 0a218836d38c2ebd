//! The scenario's `[expert]` table against its task (DESIGN §6): the
//! task's defaults (comparison, tie thresholds: [`MAZE_TIE`], [`EXACT`]),
//! the scripted expert a scenario asks for, and the table's checks.

use super::schema::{RobotScenario, Task};
use super::validate::{field_err, real, Checked};
use crate::expert::{Comparison, Expert, EXACT, MAZE_TIE};
use crate::limits;
use crate::teacher::Noise;

impl Task {
    /// What the task's expert compares.
    pub fn comparison(self) -> Comparison {
        match self {
            Task::Maze => Comparison::Reach,
            Task::TwoRobot | Task::Swarm => Comparison::Tiles,
        }
    }

    /// The task's tie thresholds when the scenario sets none: the maze's
    /// [`MAZE_TIE`] (paper §4.3), [`EXACT`] otherwise.
    pub fn default_expert(self) -> Expert {
        match self {
            Task::Maze => MAZE_TIE,
            Task::TwoRobot | Task::Swarm => EXACT,
        }
    }
}

impl RobotScenario {
    /// Fill the `[expert]` fields left unset with the task's defaults, so a
    /// parsed (or recorded, then re-read) scenario states every one of them.
    pub fn resolve_defaults(&mut self) {
        let task = self.task.default_expert();
        let e = &mut self.expert;
        e.comparison.get_or_insert(self.task.comparison());
        e.tie_steps.get_or_insert(task.tie_steps);
        e.tie_distance.get_or_insert(task.tie_distance);
    }

    /// The honest scripted expert of this scenario: the task's tie rule
    /// with the table's thresholds (its noise is `self.expert.noise`).
    pub fn scripted_expert(&self) -> Expert {
        let task = self.task.default_expert();
        Expert {
            tie_steps: self.expert.tie_steps.unwrap_or(task.tie_steps),
            tie_distance: self.expert.tie_distance.unwrap_or(task.tie_distance),
        }
    }

    /// The `[expert]` table: the comparison is the task's, the ties are in
    /// range (and zero where the comparison has none), the noise model's
    /// parameter is in range.
    pub(super) fn check_expert(&self) -> Checked {
        let e = &self.expert;
        let wanted = self.task.comparison();
        if let Some(c) = e.comparison {
            if c != wanted {
                return Err(field_err(
                    "expert.comparison",
                    format!(
                        "\"{c}\" in a {} task: accepted \"{wanted}\" (the task fixes what the \
                         expert compares)",
                        self.task
                    ),
                ));
            }
        }
        let ties = [
            ("expert.tie_steps", limits::expert::TIE_STEPS, e.tie_steps),
            (
                "expert.tie_distance",
                limits::expert::TIE_DISTANCE,
                e.tie_distance,
            ),
        ];
        for (path, bound, value) in ties {
            let Some(value) = value else { continue };
            real(path, bound, value)?;
            if wanted == Comparison::Tiles && value != 0.0 {
                return Err(field_err(
                    path,
                    format!(
                        "{value} in a {} task: accepted 0 (tile counts tie only when equal; \
                         `expert.noise = {{ model = \"equal\", threshold = … }}` gives a tolerance)",
                        self.task
                    ),
                ));
            }
        }
        match e.noise {
            Noise::None => Ok(()),
            Noise::Stochastic { beta } => {
                real("expert.noise.beta", limits::expert::noise::BETA, beta)
            }
            Noise::Mistake { epsilon } | Noise::Skip { epsilon } => real(
                "expert.noise.epsilon",
                limits::expert::noise::EPSILON,
                epsilon,
            ),
            Noise::Equal { threshold } => real(
                "expert.noise.threshold",
                limits::expert::noise::THRESHOLD,
                threshold,
            ),
            Noise::Myopic { gamma } => {
                real("expert.noise.gamma", limits::expert::noise::GAMMA, gamma)
            }
        }
    }
}
