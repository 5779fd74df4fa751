//! Thin helpers over faer for the few dense operations the library needs.
