//! Unit systems and conversions. Everything is converted once, on load, to SI.
