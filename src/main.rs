//! The `anticipator` command line: flags ([`cli`]) -> one [`app::Job`] ->
//! [`app::run`] -> [`render::render`] in the asked format. Progress bars and
//! the flag names in error messages are the only things it adds.
//!
//! Exit status: 0 on success (also when standard output is a closed pipe,
//! `| head`), 1 on an error or a failed outcome, 2 on a flag clap refuses.

use std::cell::RefCell;
use std::io::{IsTerminal, Write as _};
use std::process::ExitCode;

use anticipator::{Error, app, render};

mod cli;

/// The library's name of a command option -> the flag that sets it.
const FLAGS: [(&str, &str); 25] = [
    ("learning_rate", "--learning-rate"),
    ("target_error", "--target-error"),
    ("init_scale", "--init-scale"),
    ("max_epochs", "--max-epochs"),
    ("hidden", "--hidden"),
    ("tuning_chips", "--tuning-chips"),
    ("held_out_chips", "--held-out-chips"),
    ("epochs", "--epochs"),
    ("runs", "--runs"),
    ("max_work", "--max-work"),
    ("scenario", "--scenario"),
    ("object", "--object"),
    ("period", "--period"),
    ("vision_latency", "--vision-latency"),
    ("horizon", "--horizon"),
    ("model", "--model"),
    ("samples", "--samples"),
    ("param", "--param"),
    ("budget", "--budget"),
    ("budget_pct", "--budget"),
    ("sweep parameter", "--param"),
    ("noise", "--noise"),
    ("noise_level", "--noise-level"),
    ("format", "--format"),
    ("chips_sampled", "--chips-sampled"),
];

fn flag(term: &str) -> Option<&'static str> {
    FLAGS.iter().find(|(t, _)| *t == term).map(|(_, f)| *f)
}

/// `e` with the library's option names replaced by the flags: a wrong
/// option value (`scenario: nope: ...` -> `--scenario: nope: ...`) and a
/// field of the command's options (`options: period: ...` -> `options:
/// --period: ...`; the object kind reads `--object spatial but ...`).
fn in_flag_terms(e: Error) -> anyhow::Error {
    let Error::Invalid {
        source_name,
        field,
        message,
    } = e
    else {
        return e.into();
    };
    if let Some(f) = flag(&source_name) {
        return Error::invalid(f, field, message).into();
    }
    match flag(&field) {
        Some("--object") if source_name == "options" => anyhow::anyhow!("--object {message}"),
        Some(f)
            if matches!(
                source_name.as_str(),
                "options"
                    | "predict"
                    | "sweep"
                    | "training"
                    | "retraining"
                    | "table1"
                    | "report"
                    | "compare"
                    | "budget"
                    | "monte carlo"
                    | "drift study"
            ) =>
        {
            Error::invalid(source_name, f, message).into()
        }
        _ => Error::invalid(source_name, field, message).into(),
    }
}

/// Bars and spinners on standard error, hidden when it is not a terminal.
#[derive(Default)]
struct Bars(RefCell<Option<indicatif::ProgressBar>>);

impl app::Progress for Bars {
    fn begin(&self, what: &str, steps: Option<u64>) {
        use indicatif::{ProgressBar, ProgressStyle};
        let bar = if !std::io::stderr().is_terminal() {
            ProgressBar::hidden()
        } else if let Some(len) = steps {
            let bar = ProgressBar::new(len);
            let template = format!("{what} {{bar:40}} {{pos}}/{{len}} {{msg}} eta {{eta}}");
            if let Ok(style) = ProgressStyle::with_template(&template) {
                bar.set_style(style);
            }
            bar
        } else {
            let bar = ProgressBar::new_spinner();
            let template = format!("{{spinner}} {what} {{elapsed}}");
            if let Ok(style) = ProgressStyle::with_template(&template) {
                bar.set_style(style);
            }
            bar.enable_steady_tick(std::time::Duration::from_millis(120));
            bar
        };
        *self.0.borrow_mut() = Some(bar);
    }

    fn step(&self, done: u64, message: Option<String>) {
        if let Some(bar) = &*self.0.borrow() {
            bar.set_position(done);
            if let Some(m) = message {
                bar.set_message(m);
            }
        }
    }

    fn end(&self) {
        if let Some(bar) = self.0.borrow_mut().take() {
            bar.finish_and_clear();
        }
    }
}

/// Runs the command; `Ok(false)` is a failed outcome already reported.
fn run() -> anyhow::Result<bool> {
    let (job, format) = cli::parse();
    let outcome = app::run(job, &Bars::default()).map_err(in_flag_terms)?;
    for note in &outcome.notes {
        eprintln!("{note}");
    }
    let text = render::render(&outcome.output, format)?;
    let mut stdout = std::io::stdout().lock();
    stdout.write_all(text.as_bytes())?;
    stdout.flush()?;
    for line in &outcome.diagnostics {
        eprintln!("{line}");
    }
    Ok(!outcome.failed)
}

fn main() -> ExitCode {
    match run() {
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => ExitCode::FAILURE,
        Err(e) => {
            if let Some(io) = e.downcast_ref::<std::io::Error>()
                && io.kind() == std::io::ErrorKind::BrokenPipe
            {
                return ExitCode::SUCCESS;
            }
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}
