//! The status file of `datamule replan --status` (JSON, `datamule-status` version 1, issue 25):
//! what the robots' logs say they had read by the replan time, node by node. Each entry
//! overrides the plan's own timetable for that node and robot; nodes not listed are taken as
//! the timetable says. The schema is `docs/status.schema.json`.
//!
//! ```
//! let text = r#"{"format": "datamule-status", "version": 1,
//!                "read": [{"agent": 0, "node": "N3", "bytes": 120000.0}]}"#;
//! let status = datamule_format::StatusFile::from_json_str(text, "status.json")?;
//! assert_eq!((status.read[0].agent, status.read[0].bytes), (0, 120_000.0));
//! # Ok::<(), datamule_format::StatusFileError>(())
//! ```

use serde::{Deserialize, Serialize};

/// The value of [`StatusFile::format`].
pub const STATUS_FORMAT: &str = "datamule-status";
/// The version this crate reads and writes.
pub const STATUS_VERSION: u32 = 1;

/// What was read by the replan time, from the robots' logs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(deny_unknown_fields)]
pub struct StatusFile {
    /// Always [`STATUS_FORMAT`] (`"datamule-status"`).
    pub format: String,
    /// [`STATUS_VERSION`] (1).
    pub version: u32,
    /// One entry per node a robot had begun to read by the replan time.
    pub read: Vec<NodeRead>,
}

/// The bytes one robot had read from one node by the replan time.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(deny_unknown_fields)]
pub struct NodeRead {
    /// The robot's agent index in the plan (0-based, as `agent` in the plan file; the command
    /// line numbers robots from 1).
    pub agent: usize,
    /// The sensor node's id.
    pub node: String,
    /// The bytes read, at least 0 and at most the node's data.
    pub bytes: f64,
}

/// Why a status file could not be read.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum StatusFileError {
    /// The text is not status JSON: fix it at the given line and column.
    #[error("{origin}:{line}:{column}: {message}")]
    Parse {
        /// The file name.
        origin: String,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// What the parser said.
        message: String,
    },
    /// The `format` or `version` field is not this format's.
    #[error("{origin}: format `{format}` version {version}, expected `datamule-status` version 1")]
    WrongFormat {
        /// The file name.
        origin: String,
        /// The format found.
        format: String,
        /// The version found.
        version: u32,
    },
}

impl StatusFile {
    /// Parses status JSON and checks `format` and `version`; `origin` names the text in errors.
    ///
    /// # Errors
    /// [`StatusFileError::Parse`] (with line and column), [`StatusFileError::WrongFormat`].
    pub fn from_json_str(text: &str, origin: &str) -> Result<StatusFile, StatusFileError> {
        let status: StatusFile =
            serde_json::from_str(crate::scenario::strip_bom(text)).map_err(|error| {
                let (line, column, message) = crate::plan::json_error_place(&error);
                StatusFileError::Parse {
                    origin: origin.to_string(),
                    line,
                    column,
                    message,
                }
            })?;
        if status.format != STATUS_FORMAT || status.version != STATUS_VERSION {
            return Err(StatusFileError::WrongFormat {
                origin: origin.to_string(),
                format: status.format,
                version: status.version,
            });
        }
        Ok(status)
    }
}
