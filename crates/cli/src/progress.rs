//! Progress bars on standard error for commands that run longer than a second (indicatif),
//! silent when standard error is not a terminal.

use std::io::IsTerminal;

/// A bar of `steps` steps with the elapsed time and a message, or `None` when standard error is
/// not a terminal (pipes, files, tests).
pub(crate) fn progress_bar(steps: usize) -> Option<indicatif::ProgressBar> {
    if !std::io::stderr().is_terminal() {
        return None;
    }
    let bar = indicatif::ProgressBar::new(steps as u64);
    let style = indicatif::ProgressStyle::with_template(
        "{spinner} [{elapsed_precise}] {bar:30} {pos}/{len} {msg}",
    )
    .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar());
    bar.set_style(style);
    bar.enable_steady_tick(std::time::Duration::from_millis(200));
    Some(bar)
}
