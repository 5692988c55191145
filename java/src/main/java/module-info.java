/**
 * diffkin as a named module: its one package, and what it reads. Jackson reads and writes the
 * model files; the JDK's XML parser reads URDFs. The built-in models are resources of the
 * module ({@code io/github/diffkin/models/}), which only diffkin itself reads.
 */
module io.github.diffkin {
    requires com.fasterxml.jackson.databind;
    requires java.xml;

    exports io.github.diffkin;
}
