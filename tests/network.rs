//! The network, its training and its model files.

use std::path::Path;

use anticipator::net::train_paper_network;
use anticipator::net::{
    DEFAULT_MODEL_JSON, ModelFile, Network, TrainConfig, Trainer, TrainingSet, default_model,
};

use crate::common::{temp_dir, write};

#[test]
fn training_with_seed_1_reaches_the_target_and_reproduces_the_shipped_model_bit_for_bit() {
    let (file, outcome) = train_paper_network(&TrainConfig::default(), |_| {}).unwrap();
    assert!(outcome.reached_target);
    assert!(outcome.max_error <= 0.02);
    assert!(outcome.epochs < 22_000);
    let (shipped, _) = default_model().unwrap();
    assert_eq!(
        file, shipped,
        "retraining with the default config must give the shipped model exactly"
    );
    // And the curve is monotone in the sense the stopping rule needs: the last
    // point is the first one at or below the target.
    let first_below = outcome.curve.iter().position(|s| s.max <= 0.02).unwrap();
    assert_eq!(first_below, outcome.curve.len() - 1);
}

#[test]
fn the_same_seed_gives_identical_weights_and_another_seed_does_not() {
    let config = |seed| TrainConfig {
        seed,
        max_epochs: 40,
        target_error: 0.0,
        ..TrainConfig::default()
    };
    let set = TrainingSet::paper();
    let a = Trainer::new(config(7)).unwrap().run(&set, |_| {});
    let b = Trainer::new(config(7)).unwrap().run(&set, |_| {});
    let c = Trainer::new(config(8)).unwrap().run(&set, |_| {});
    assert_eq!(a.network, b.network);
    assert_eq!(a.curve, b.curve);
    assert_ne!(a.network, c.network);
    assert_eq!(a.epochs, 40);
}

#[test]
fn training_lowers_the_error() {
    let set = TrainingSet::paper();
    let out = Trainer::new(TrainConfig {
        max_epochs: 300,
        target_error: 0.0,
        ..TrainConfig::default()
    })
    .unwrap()
    .run(&set, |_| {});
    assert!(
        out.curve[300].rms < 0.5 * out.curve[0].rms,
        "{:?} -> {:?}",
        out.curve[0],
        out.curve[300]
    );
}

#[test]
fn bad_training_parameters_are_refused() {
    for config in [
        TrainConfig {
            learning_rate: -1.0,
            ..TrainConfig::default()
        },
        TrainConfig {
            init_scale: f64::NAN,
            ..TrainConfig::default()
        },
        TrainConfig {
            shape: vec![3, 20, 2],
            ..TrainConfig::default()
        },
        TrainConfig {
            shape: vec![4, 20, 1],
            ..TrainConfig::default()
        },
        TrainConfig {
            shape: vec![3, 0, 1],
            ..TrainConfig::default()
        },
    ] {
        assert!(Trainer::new(config).is_err());
    }
}

#[test]
fn model_files_round_trip_bit_for_bit_in_both_formats() {
    // A freshly trained network: its weights have full 53-bit mantissas that
    // no decimal file has rounded yet.
    let config = TrainConfig {
        max_epochs: 25,
        ..TrainConfig::default()
    };
    let (file, outcome) = train_paper_network(&config, |_| {}).unwrap();
    let network = outcome.network;
    let dir = temp_dir();
    for name in ["m.json", "m.ron"] {
        let path = dir.path().join(name);
        file.save(&path).unwrap();
        let (back, net) = ModelFile::load(&path).unwrap();
        assert_eq!(back, file, "{name}");
        assert_eq!(net, network, "{name}");
        for (l, m) in net.layers().iter().zip(network.layers()) {
            let bits = |x: &[f64]| x.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(l.weights_by_input()), bits(m.weights_by_input()));
            assert_eq!(bits(l.biases()), bits(m.biases()));
        }
    }
}

#[test]
fn the_json_form_has_exactly_the_documented_shape() {
    let v: serde_json::Value = serde_json::from_str(DEFAULT_MODEL_JSON).unwrap();
    assert_eq!(v["format"], "anticipator-model");
    assert_eq!(v["version"], 1);
    assert_eq!(v["activation"], "bipolar_sigmoid");
    assert_eq!(v["rho"], 22.5);
    let layers = v["layers"].as_array().unwrap();
    assert_eq!(layers.len(), 3);
    let shape: Vec<(usize, usize)> = layers
        .iter()
        .map(|l| {
            (
                l["weights"].as_array().unwrap().len(),
                l["weights"][0].as_array().unwrap().len(),
            )
        })
        .collect();
    assert_eq!(shape, [(20, 3), (20, 20), (1, 20)]);
    assert_eq!(layers[2]["biases"].as_array().unwrap().len(), 1);
    for key in ["seed", "epochs", "max_error", "rms_error"] {
        assert!(v["training"].get(key).is_some(), "training.{key}");
    }
    // weights[i][j] is from input j to unit i.
    let (_, net) = default_model().unwrap();
    assert_eq!(
        v["layers"][0]["weights"][5][2].as_f64().unwrap(),
        net.layers()[0].weight(5, 2)
    );
}

fn refused(name: &str, text: &str, expect: &[&str]) {
    let dir = temp_dir();
    let path = write(&dir, name, text);
    let e = ModelFile::load(&path).unwrap_err().to_string();
    assert!(e.contains(name), "error names the file: {e}");
    for want in expect {
        assert!(e.contains(want), "error {e:?} should mention {want:?}");
    }
}

#[test]
fn corrupt_model_files_are_refused_with_file_field_and_value() {
    let good = DEFAULT_MODEL_JSON;
    let v: serde_json::Value = serde_json::from_str(good).unwrap();
    let with = |f: &dyn Fn(&mut serde_json::Value)| {
        let mut v = v.clone();
        f(&mut v);
        serde_json::to_string(&v).unwrap()
    };
    refused(
        "version.json",
        &with(&|v| v["version"] = 2.into()),
        &["version", "2"],
    );
    refused(
        "format.json",
        &with(&|v| v["format"] = "other".into()),
        &["format", "other"],
    );
    refused(
        "act.json",
        &with(&|v| v["activation"] = "relu".into()),
        &["activation", "relu"],
    );
    refused(
        "row.json",
        &with(&|v| {
            v["layers"][1]["weights"][4]
                .as_array_mut()
                .unwrap()
                .pop()
                .map(|_| ())
                .unwrap()
        }),
        &["layers[1].weights[4]", "19 weights"],
    );
    refused(
        "bias.json",
        &with(&|v| {
            v["layers"][0]["biases"]
                .as_array_mut()
                .unwrap()
                .push(0.5.into())
        }),
        &["layers[0].biases", "21 biases"],
    );
    refused(
        "out.json",
        &with(&|v| {
            let row = v["layers"][2]["weights"][0].clone();
            v["layers"][2]["weights"].as_array_mut().unwrap().push(row);
            v["layers"][2]["biases"]
                .as_array_mut()
                .unwrap()
                .push(0.0.into());
        }),
        &["layers[2]", "2 output units"],
    );
    refused(
        "rho.json",
        &with(&|v| v["rho"] = (-1.0).into()),
        &["rho", "-1"],
    );
    refused(
        "unknown.json",
        &with(&|v| v["extra"] = 1.into()),
        &["extra"],
    );
    // JSON cannot hold NaN; a string in its place is a type error with a position.
    refused(
        "nan.json",
        &with(&|v| v["layers"][0]["weights"][0][0] = "NaN".into()),
        &["nan.json:"],
    );
    refused("syntax.json", "{\"format\": ", &["syntax.json:1:"]);
    refused(
        "syntax.ron",
        "(format: \"anticipator-model\", version: 1,",
        &["syntax.ron:"],
    );
    let dir = temp_dir();
    let p = write(&dir, "model.txt", good);
    assert!(
        ModelFile::load(&p)
            .unwrap_err()
            .to_string()
            .contains(".ron or .json")
    );
    assert!(ModelFile::load(Path::new("/nonexistent/m.json")).is_err());
}

#[test]
fn non_finite_weights_in_ron_are_refused_with_their_path() {
    let (mut file, _) = default_model().unwrap();
    file.layers[1].weights[3][7] = f64::NAN;
    let dir = temp_dir();
    let path = dir.path().join("nan.ron");
    file.save(&path).unwrap();
    let e = ModelFile::load(&path).unwrap_err().to_string();
    assert!(
        e.contains("layers[1].weights[3][7]") && e.contains("NaN"),
        "{e}"
    );
}

#[test]
fn a_network_of_other_hidden_sizes_trains_and_loads() {
    let config = TrainConfig {
        shape: vec![3, 8, 1],
        max_epochs: 20,
        ..TrainConfig::default()
    };
    let (file, _) = train_paper_network(&config, |_| {}).unwrap();
    let net = file.network("test").unwrap();
    assert_eq!(net.shape(), vec![3, 8, 1]);
    assert_eq!(Network::PAPER_SHAPE, [3, 20, 20, 1]);
}
