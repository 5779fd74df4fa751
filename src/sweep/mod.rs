//! Parameter sweeps: parallel, resumable, deterministic.
