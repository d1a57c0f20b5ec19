//! Integration tests of the dsp model.
