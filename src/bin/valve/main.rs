//! The `valve` command line tool.

fn main() {}
