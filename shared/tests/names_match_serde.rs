//! Every variant is spelt once. The fieldless enums are declared with
//! `named_enum!`, whose one literal per variant is both `name()` and serde's
//! rename; the check below goes through each enum's own `ALL`, so it holds
//! for a variant added later without this file changing. The noise models
//! carry parameters, so their tag is serde's `rename_all`: it must agree
//! with `NoiseModel`'s names, checked for every model through an exhaustive
//! `match` (a new model does not compile here until it has an example).

use serde::Serialize;
use serde_json::{json, Value};
use swarm_ppl_shared::expert::Comparison;
use swarm_ppl_shared::log_format::LogFormat;
use swarm_ppl_shared::ppl::Algorithm;
use swarm_ppl_shared::scenario::{StartMode, Task};
use swarm_ppl_shared::teacher::{Answer, Counting, Noise, NoiseModel, Protocol};

/// Each of `all` is written by serde as its `name` and read back from it.
fn serde_spells_as_named<T>(all: &[T], name: impl Fn(T) -> &'static str)
where
    T: Serialize + serde::de::DeserializeOwned + Copy + PartialEq + std::fmt::Debug,
{
    for &v in all {
        assert_eq!(serde_json::to_value(v).unwrap(), json!(name(v)), "{v:?}");
        let back: T = serde_json::from_value(json!(name(v))).unwrap();
        assert_eq!(back, v);
    }
}

#[test]
fn unit_enums_are_written_by_their_names() {
    serde_spells_as_named(&Algorithm::ALL, Algorithm::name);
    serde_spells_as_named(&Task::ALL, Task::name);
    serde_spells_as_named(&StartMode::ALL, StartMode::name);
    serde_spells_as_named(&Answer::ALL, Answer::name);
    serde_spells_as_named(&Protocol::ALL, Protocol::name);
    serde_spells_as_named(&Counting::ALL, Counting::name);
    serde_spells_as_named(&Comparison::ALL, Comparison::name);
    serde_spells_as_named(&LogFormat::ALL, LogFormat::name);
}

/// A value of `model` (its parameters do not matter to its tag).
fn example(model: NoiseModel) -> Noise {
    match model {
        NoiseModel::None => Noise::None,
        NoiseModel::Stochastic => Noise::Stochastic { beta: 1.0 },
        NoiseModel::Mistake => Noise::Mistake { epsilon: 0.1 },
        NoiseModel::Skip => Noise::Skip { epsilon: 0.1 },
        NoiseModel::Equal => Noise::Equal { threshold: 1.0 },
        NoiseModel::Myopic => Noise::Myopic { gamma: 0.9 },
    }
}

#[test]
fn noise_models_are_named_as_their_tag() {
    for model in NoiseModel::ALL {
        let noise = example(model);
        assert_eq!(noise.model(), model);
        let tagged: Value = serde_json::to_value(noise).unwrap();
        assert_eq!(tagged["model"], json!(model.name()), "{tagged}");
    }
}
