//! Library errors as gRPC status codes. Every message names the bad field or entity.
//!
//! | library error | code |
//! |---|---|
//! | unknown agent, unknown entity | `NOT_FOUND` |
//! | agent name taken | `ALREADY_EXISTS` |
//! | version conflict | `FAILED_PRECONDITION` |
//! | bad name, bad statement, unreadable document, malformed REG or SPARQL request, a SPARQL request past its bounds (nesting, weight, patterns) | `INVALID_ARGUMENT` |
//! | a SPARQL result or update too large, no thread for a heavy request | `RESOURCE_EXHAUSTED` |
//!
//! `DEADLINE_EXCEEDED` comes from [`super::run`], `RESOURCE_EXHAUSTED` from the size limits
//! ([`super::limits`]) and the cursor table, `INTERNAL` from a caught panic.

use kbreg_core::KbError;
use kbreg_core::kb::Origin;
use kbreg_core::reg::RegError;
use kbreg_core::sparql::SparqlError;
use tonic::{Code, Status};

/// A knowledge-base error.
pub(super) fn kb(e: KbError) -> Status {
    let code = match &e {
        KbError::UnknownAgent(_) | KbError::UnknownEntity { .. } => Code::NotFound,
        KbError::AmbiguousName { .. } => Code::InvalidArgument,
        KbError::AgentExists(_) => Code::AlreadyExists,
        KbError::VersionConflict { .. } => Code::FailedPrecondition,
        // only shutdown cancels a write whose caller is still there to hear it
        KbError::Cancelled(_) => Code::Unavailable,
        KbError::TooLate(_) => Code::DeadlineExceeded,
        KbError::BadAgentName(_) | KbError::BadStatement { .. } | KbError::Load { .. } => {
            Code::InvalidArgument
        }
        // the store failed: the write was refused, the server must be looked at
        KbError::Journal(_) => Code::Unavailable,
    };
    Status::new(code, e.to_string())
}

/// A knowledge-base error from a batch of changes sent as `field` (`changes`,
/// `overlay.changes`): the library's `change #3` becomes `changes[3]`.
pub(super) fn batch(e: KbError, field: &str) -> Status {
    match e {
        KbError::BadStatement { origin, message } => {
            let at = match origin {
                Origin::Change(i) => format!("{field}[{i}]"),
                Origin::File(..) => format!("{field}: {origin}"),
            };
            invalid(&at, &message)
        }
        other => kb(other),
    }
}

/// A REG error.
pub(super) fn reg(e: RegError) -> Status {
    match e {
        RegError::Kb(k) => kb(k),
        RegError::Invalid(m) => Status::invalid_argument(m),
    }
}

/// A SPARQL error.
pub(super) fn sparql(e: SparqlError) -> Status {
    match e {
        SparqlError::Kb(k) => kb(k),
        e @ (SparqlError::TooLarge { .. }
        | SparqlError::TooManyChanges { .. }
        | SparqlError::Resources(_)) => Status::resource_exhausted(e.to_string()),
        e if e.is_cancelled() => {
            Status::unavailable("the request was cancelled (the server is stopping)")
        }
        other => Status::invalid_argument(other.to_string()),
    }
}

/// A piece of a request quoted in an error, cut to 200 characters (a client may send a
/// megabyte-long name; its error need not carry it back).
pub(crate) fn clip(text: &str) -> std::borrow::Cow<'_, str> {
    const MAX: usize = 200;
    match text.char_indices().nth(MAX) {
        None => text.into(),
        Some((at, _)) => format!("{}… ({} bytes)", &text[..at], text.len()).into(),
    }
}

/// An invalid field.
pub(super) fn invalid(field: &str, message: &str) -> Status {
    Status::invalid_argument(format!("{field}: {message}"))
}

/// The same status, its message prefixed by the field it concerns.
pub(super) fn at(field: &str, s: Status) -> Status {
    Status::new(s.code(), format!("{field}: {}", s.message()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn batch_errors_name_the_element() {
        let e = KbError::BadStatement {
            origin: Origin::Change(2),
            message: "unknown property `isOnTop`".into(),
        };
        let s = batch(e, "overlay.changes");
        assert_eq!(s.code(), Code::InvalidArgument);
        assert_eq!(
            s.message(),
            "overlay.changes[2]: unknown property `isOnTop`"
        );
        let s = kb(KbError::VersionConflict {
            agent: "a".into(),
            expected: 1,
            actual: 2,
        });
        assert_eq!(s.code(), Code::FailedPrecondition);
    }
}
