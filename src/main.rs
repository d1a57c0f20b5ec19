//! The `anticipator` command line: flags ([`cli`]) -> one [`app::Job`] ->
//! [`app::run`] -> its page -> [`render::render`] in the asked format. Progress bars and
//! the flag names in error messages ([`cli::flag`]) are the only things it
//! adds.
//!
//! Exit status: 0 on success (also when standard output is a closed pipe,
//! `| head`), 1 on an error or a failed outcome, 2 on a flag clap refuses.

use std::io::IsTerminal;
use std::process::ExitCode;
use std::sync::Mutex;

use anticipator::{CommandOption, Error, app, render};

mod cli;

/// `e` in the terms of the command line: an option of a command is named
/// by its flag (`options: --period: 0: must be positive`, `--scenario:
/// nope: ...`; the object kind reads `--object spatial but ...`).
fn in_flag_terms(e: Error) -> anyhow::Error {
    match e {
        Error::InvalidOption {
            option: CommandOption::Object,
            message,
            ..
        } => anyhow::anyhow!("{} {message}", cli::flag(CommandOption::Object)),
        Error::InvalidOption {
            owner,
            option,
            message,
        } => anyhow::anyhow!("{owner}: {}: {message}", cli::flag(option)),
        Error::InvalidValue {
            option,
            value,
            message,
        } => anyhow::anyhow!("{}: {value}: {message}", cli::flag(option)),
        e => e.into(),
    }
}

/// Bars and spinners on standard error, hidden when it is not a terminal.
#[derive(Default)]
struct Bars(Mutex<Option<indicatif::ProgressBar>>);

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
        *self.0.lock().unwrap_or_else(|e| e.into_inner()) = Some(bar);
    }

    fn step(&self, done: u64, message: Option<String>) {
        if let Some(bar) = &*self.0.lock().unwrap_or_else(|e| e.into_inner()) {
            bar.set_position(done);
            if let Some(m) = message {
                bar.set_message(m);
            }
        }
    }

    fn end(&self) {
        if let Some(bar) = self.0.lock().unwrap_or_else(|e| e.into_inner()).take() {
            bar.finish_and_clear();
        }
    }
}

/// Runs the command; `Ok(false)` is a failed outcome already reported.
fn run() -> anyhow::Result<bool> {
    anticipator::error::set_option_names(cli::flag);
    let (job, format) = cli::parse();
    let outcome = app::run(job, &Bars::default()).map_err(in_flag_terms)?;
    for note in &outcome.notes {
        eprintln!("{note}");
    }
    let text = render::render(&outcome.page, format)?;
    anticipator::io::output::write_stdout(text.as_bytes())?;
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
            // A closed pipe (`| head`) is a reader that has what it wants.
            if e.downcast_ref::<Error>().is_some_and(Error::is_closed_pipe) {
                return ExitCode::SUCCESS;
            }
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}
