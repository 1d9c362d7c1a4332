//! Errors of case loading, validation and running. Every message names the key, the value
//! and what is allowed.

use std::path::PathBuf;

/// Anything wrong with a case file or a run.
#[derive(Debug, thiserror::Error)]
pub enum CaseError {
    /// The case file could not be read.
    #[error("cannot read case file {}: {cause}", path.display())]
    Read {
        /// The file.
        path: PathBuf,
        /// Why (in the message, not a separate error source, so that it is printed once).
        cause: std::io::Error,
    },
    /// The file is not valid TOML.
    #[error("{}: not valid TOML: {message}", path.display())]
    Syntax {
        /// The file.
        path: PathBuf,
        /// The parser's message.
        message: String,
    },
    /// A key is unknown, missing or of the wrong type.
    #[error("`{key}`: {message}")]
    Schema {
        /// Dotted key path.
        key: String,
        /// What is wrong.
        message: String,
    },
    /// A value is outside what is allowed.
    #[error("`{key}` = {value}: {allowed}")]
    Invalid {
        /// Dotted key path.
        key: String,
        /// The value given.
        value: String,
        /// What is allowed.
        allowed: String,
    },
    /// A `--set key=value` override is malformed.
    #[error("--set {arg}: {message}")]
    Override {
        /// The argument.
        arg: String,
        /// What is wrong.
        message: String,
    },
    /// A checkpoint cannot be used.
    #[error("checkpoint {}: {reason}", path.display())]
    Checkpoint {
        /// The checkpoint file.
        path: PathBuf,
        /// What is wrong with it.
        reason: String,
    },
    /// The run went wrong (a non-finite value, a bound or a limit broken) and was stopped.
    #[error("fault at {fault}; {}{}", checkpoint.as_ref().map(|p| format!("the last good state is in {} (wetpack run --restart continues from it)", p.display())).unwrap_or_else(|| "the last good state could not be saved".into()), diagnostic.as_ref().map(|p| format!(", details in {}", p.display())).unwrap_or_default())]
    Fault {
        /// What went wrong, where.
        fault: Box<crate::faults::Fault>,
        /// The checkpoint of the last good state, if it was written.
        checkpoint: Option<PathBuf>,
        /// fault.json, if it was written.
        diagnostic: Option<PathBuf>,
    },
    /// Writing results failed.
    #[error("cannot write {}: {cause}", path.display())]
    Write {
        /// The file.
        path: PathBuf,
        /// Why (in the message, not a separate error source, so that it is printed once).
        cause: std::io::Error,
    },
}

impl CaseError {
    /// An out-of-range value.
    pub fn invalid(key: impl Into<String>, value: impl std::fmt::Display, allowed: impl Into<String>) -> Self {
        CaseError::Invalid { key: key.into(), value: value.to_string(), allowed: allowed.into() }
    }
}
