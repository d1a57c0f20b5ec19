//! Integration tests of the analog model.
