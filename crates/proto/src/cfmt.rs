//! C `printf` number formatting (`%g`, `%f`, `%d`) in the C locale (`protocol.md` §0.2).
