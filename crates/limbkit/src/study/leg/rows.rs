//! `limbkit reproduce` rows of the leg study.

use crate::error::Error;
use crate::report::OutputSet;
use crate::study::reproduce::Row;

/// The leg study's reproduction rows and outputs.
///
/// # Errors
/// [`Error::Internal`] if the built-in study fails (tested not to).
pub fn leg_rows() -> Result<(Vec<Row>, OutputSet), Error> {
    Ok((Vec::new(), OutputSet::new()))
}
