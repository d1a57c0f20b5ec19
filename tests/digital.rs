//! Integration tests of the digital model.
