/**
 * The consumer as a named module: it compiles only if the diffkin jar is the module
 * io.github.diffkin, and runs only if that module requires what diffkin needs (Jackson).
 */
module io.github.diffkin.consumer {
    requires io.github.diffkin;
}
