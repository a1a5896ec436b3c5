"""STL: typed AST, parser, quantitative semantics and the planning fragment."""
