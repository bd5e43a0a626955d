//! record (being built; see the issue tracker)
