//! The command line's failures and the exit status of each, in one place: bad input of any
//! kind exits 2 with one line, a GPU asked for and not found exits 3. (A check or comparison
//! that runs and fails is not an error: its command returns exit status 1 itself.)

use std::process::ExitCode;

use refshade::catalogue::InputError;
use refshade::env::EnvError;
use refshade::lut::LutError;
use refshade::render::RenderError;

/// Why a command stopped.
#[derive(Debug, thiserror::Error)]
pub enum CliError {
    /// Bad options, values or files, said in one line.
    #[error("{0}")]
    Usage(String),
    /// A catalogue call that cannot be made.
    #[error(transparent)]
    Input(#[from] InputError),
    /// `eval`'s words that do not make a call.
    #[error(transparent)]
    Words(#[from] crate::words::WordsError),
    /// An environment that cannot be read or prefiltered.
    #[error(transparent)]
    Env(#[from] EnvError),
    /// A LUT that cannot be baked.
    #[error(transparent)]
    Lut(#[from] LutError),
    /// A scene that cannot be rendered.
    #[error(transparent)]
    Render(#[from] RenderError),
    /// The GPU refused the work (a shader, a pass, the read-back).
    #[error("{0}")]
    Gpu(String),
    /// A GPU was asked for and no adapter exists.
    #[error("{0}")]
    NoAdapter(String),
}

impl CliError {
    /// The exit status this failure ends the process with.
    pub fn exit_code(&self) -> ExitCode {
        match self {
            CliError::NoAdapter(_) => ExitCode::from(3),
            _ => ExitCode::from(2),
        }
    }
}
