//! course (being built; see the issue tracker)
