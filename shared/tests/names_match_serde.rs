//! Every enum that spells its variants twice — `name()` for messages and
//! file names, serde's `kebab-case` for scenario and results files — spells
//! them alike: a variant renamed in one place and not the other fails here.

use serde::Serialize;
use serde_json::{json, Value};
use swarm_ppl_shared::expert::Comparison;
use swarm_ppl_shared::ppl::Algorithm;
use swarm_ppl_shared::scenario::{StartMode, Task};
use swarm_ppl_shared::teacher::{Answer, Counting, Noise, Protocol};

/// `(serde's form, name())` of each value.
fn forms<T: Serialize>(values: &[T], name: impl Fn(&T) -> &'static str) -> Vec<(Value, Value)> {
    values
        .iter()
        .map(|v| (serde_json::to_value(v).unwrap(), json!(name(v))))
        .collect()
}

fn assert_alike(pairs: Vec<(Value, Value)>) {
    for (serde, name) in pairs {
        assert_eq!(serde, name, "serde writes {serde}, name() says {name}");
    }
}

#[test]
fn unit_enums_name_their_variants_as_serde_does() {
    assert_alike(forms(&Algorithm::ALL, |a| a.name()));
    assert_alike(forms(&[Task::Maze, Task::TwoRobot, Task::Swarm], |t| {
        t.name()
    }));
    let modes = [StartMode::Fixed, StartMode::Random, StartMode::RandomPerRun];
    assert_alike(forms(&modes, |m| m.name()));
    assert_alike(forms(&Answer::ALL, |a| a.name()));
    assert_alike(forms(&Protocol::ALL, |p| p.name()));
    assert_alike(forms(&Counting::ALL, |c| c.name()));
    assert_alike(forms(&[Comparison::Reach, Comparison::Tiles], |c| c.name()));
}

#[test]
fn noise_models_are_named_as_their_tag() {
    let models = [
        Noise::None,
        Noise::Stochastic { beta: 1.0 },
        Noise::Mistake { epsilon: 0.1 },
        Noise::Skip { epsilon: 0.1 },
        Noise::Equal { threshold: 1.0 },
        Noise::Myopic { gamma: 0.9 },
    ];
    for noise in models {
        let tagged = serde_json::to_value(noise).unwrap();
        assert_eq!(tagged["model"], json!(noise.name()), "{tagged}");
    }
}
