//! Helpers shared by the subcommands.

/// `println!` that does not panic when stdout is closed (`cargo xtask run ... | head`).
#[macro_export]
macro_rules! say {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        let _ = writeln!(std::io::stdout().lock(), $($arg)*);
    }};
}

/// `print!` that does not panic when stdout is closed.
#[macro_export]
macro_rules! say_raw {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        let _ = write!(std::io::stdout().lock(), $($arg)*);
    }};
}

use std::path::Path;
use std::time::Duration;

use anyhow::Context;
use indicatif::{ProgressBar, ProgressStyle};

/// Reads and validates a scenario file; the error names the file and every problem.
pub fn load_scenario(path: &Path) -> anyhow::Result<hop_scenario::Scenario> {
    let name = path.display().to_string();
    let text = std::fs::read_to_string(path).with_context(|| format!("cannot read {name}"))?;
    let scenario = hop_scenario::load(&name, &text)?;
    print_notes(&name, &scenario);
    Ok(scenario)
}

/// The number of policies a scenario will get: one progress step of the graph build each.
pub fn policy_estimate(s: &hop_scenario::Scenario) -> u64 {
    (s.ground_sections() * 6 * s.generation.energy_levels.len()) as u64
}

/// A progress bar on stderr (hidden when stderr is not a terminal).
pub fn progress_bar(len: u64, what: &str) -> ProgressBar {
    let bar = ProgressBar::new(len);
    if let Ok(style) = ProgressStyle::with_template("{msg:>16} [{bar:40}] {pos}/{len} ({elapsed})")
    {
        bar.set_style(style.progress_chars("=> "));
    }
    bar.set_message(what.to_string());
    bar
}

/// A duration as a short human string.
pub fn seconds(d: Duration) -> String {
    let s = d.as_secs_f64();
    if s >= 1.0 {
        format!("{s:.2} s")
    } else {
        format!("{:.1} ms", s * 1e3)
    }
}

/// Creates the parent folder of `path` if needed.
pub fn ensure_parent(path: &Path) -> anyhow::Result<()> {
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    }
    Ok(())
}

/// The stem of the default output files of a scenario FILE: its file stem with every character
/// outside `[A-Za-z0-9_-]` (and `.`) replaced by `_`, leading dots dropped; never empty, never a
/// path. The scenario's `name` never decides where files go.
pub fn output_stem(file: &Path) -> String {
    let stem = file
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let clean: String = stem
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || matches!(c, '-' | '_' | '.') {
                c
            } else {
                '_'
            }
        })
        .collect();
    let clean = clean.trim_start_matches('.');
    if clean.is_empty() {
        "scenario".to_owned()
    } else {
        clean.chars().take(100).collect()
    }
}

/// The default output path of a scenario FILE: `out/<stem><suffix>` (see [`output_stem`]).
pub fn default_output(file: &Path, suffix: &str) -> std::path::PathBuf {
    Path::new("out").join(format!("{}{suffix}", output_stem(file)))
}

/// Most worker threads a command starts, whatever `--threads` asks for.
pub const MAX_THREADS: usize = 256;

/// The thread cap on this machine: 4 per available core, at most [`MAX_THREADS`].
pub fn thread_cap() -> usize {
    let cores = std::thread::available_parallelism().map_or(1, std::num::NonZeroUsize::get);
    cores.saturating_mul(4).clamp(1, MAX_THREADS)
}

/// `--threads` as used: at least 1, at most [`thread_cap`], with a message when changed.
pub fn capped_threads(requested: Option<usize>) -> Option<usize> {
    let n = requested?;
    let cap = thread_cap();
    let used = n.clamp(1, cap);
    if used != n {
        eprintln!(
            "warning: --threads {n} is outside 1..={cap} (4 per available core, at most {MAX_THREADS}): using {used}"
        );
    }
    Some(used)
}

/// Text for a figure: characters XML 1.0 does not allow even escaped (control characters other
/// than tab and line breaks) become U+FFFD; plotters escapes `<`, `>`, `&` and quotes itself.
pub fn xml_text(text: &str) -> String {
    text.chars()
        .map(|c| {
            if c.is_control() && !matches!(c, '\t' | '\n' | '\r') {
                '\u{fffd}'
            } else {
                c
            }
        })
        .collect()
}

/// Prints the notes of a loaded scenario (what validation accepted with a change) on stderr.
pub fn print_notes(name: &str, scenario: &hop_scenario::Scenario) {
    for n in &scenario.notes {
        match n.location {
            Some((line, column)) => eprintln!("note: {name}:{line}:{column}: {n}"),
            None => eprintln!("note: {name}: {n}"),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn output_stems_are_file_names_inside_out() {
        assert_eq!(output_stem(Path::new("scenarios/fig7.ron")), "fig7");
        assert_eq!(output_stem(Path::new("../escaped.ron")), "escaped");
        assert_eq!(output_stem(Path::new("a b/..\u{0}x.ron")), "_x");
        assert_eq!(output_stem(Path::new("/tmp/.ron")), "ron");
        assert_eq!(output_stem(Path::new("/tmp/...")), "scenario");
        assert_eq!(output_stem(Path::new("dir/we<ird>&.ron")), "we_ird__");
        assert_eq!(
            default_output(Path::new("x/../../fig7.ron"), "-study.svg"),
            Path::new("out/fig7-study.svg")
        );
        for f in ["..", "../..", "/", ""] {
            let p = default_output(Path::new(f), ".svg");
            assert_eq!(p.parent(), Some(Path::new("out")), "{f}: {p:?}");
        }
    }

    #[test]
    fn threads_are_capped() {
        let cap = thread_cap();
        assert!((1..=MAX_THREADS).contains(&cap));
        assert_eq!(capped_threads(Some(100_000)), Some(cap));
        assert_eq!(capped_threads(Some(0)), Some(1));
        assert_eq!(capped_threads(Some(1)), Some(1));
        assert_eq!(capped_threads(None), None);
    }

    #[test]
    fn figure_text_has_no_control_characters() {
        assert_eq!(xml_text("a\u{0}b\tc\n"), "a\u{fffd}b\tc\n");
    }
}
