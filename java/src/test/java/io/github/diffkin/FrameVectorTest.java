package io.github.diffkin;

import static org.junit.jupiter.api.Assertions.assertEquals;
import static org.junit.jupiter.api.Assertions.assertFalse;
import static org.junit.jupiter.api.Assertions.assertTrue;

import com.fasterxml.jackson.databind.JsonNode;
import com.fasterxml.jackson.databind.ObjectMapper;
import com.fasterxml.jackson.databind.node.ObjectNode;
import java.io.IOException;
import java.nio.file.Files;
import java.nio.file.Path;
import java.util.ArrayList;
import java.util.List;
import java.util.stream.Stream;
import org.junit.jupiter.api.DynamicContainer;
import org.junit.jupiter.api.DynamicNode;
import org.junit.jupiter.api.DynamicTest;
import org.junit.jupiter.api.TestFactory;

/**
 * The peer-generated frame vectors of spec/vectors/frames (schema
 * {@code diffkin-frame-vectors/1}, spec/CONVENTIONS.md, sections 6.7 and 10): every case's
 * {@code T}, {@code J_space}, {@code J_body} and {@code J_hybrid} of every frame of its group,
 * to the file's {@code tolerance.abs}, asked through the conformance request (section 11)
 * with the group's frame specs. A URDF path resolves against the vector file's folder.
 */
class FrameVectorTest {
    private static final ObjectMapper JSON = new ObjectMapper();
    private static final Path FRAMES = Fixtures.repo().resolve("spec/vectors/frames");
    private static final String[] QUANTITIES = {"T", "J_space", "J_body", "J_hybrid"};

    @TestFactory
    Stream<DynamicNode> frameVectorFiles() throws IOException {
        assertTrue(Files.isDirectory(FRAMES), "no frame vectors: " + FRAMES + " is missing");
        List<Path> files;
        try (Stream<Path> paths = Files.list(FRAMES)) {
            files = paths.filter(p -> p.toString().endsWith(".json") && Files.isRegularFile(p))
                    .sorted()
                    .toList();
        }
        assertFalse(files.isEmpty(), "no frame vector files in " + FRAMES);
        List<DynamicNode> nodes = new ArrayList<>();
        for (Path file : files) {
            nodes.add(vectorFile(file));
        }
        return nodes.stream();
    }

    private static DynamicContainer vectorFile(Path file) throws IOException {
        JsonNode root = JSON.readTree(file.toFile());
        assertEquals("diffkin-frame-vectors/1", root.path("schema").asText(), file + ": schema");
        double tol = root.get("tolerance").get("abs").doubleValue();
        List<DynamicNode> tests = new ArrayList<>();
        int count = 0;
        JsonNode groups = root.get("groups");
        for (int g = 0; g < groups.size(); g++) {
            JsonNode group = groups.get(g);
            ObjectNode request = JSON.createObjectNode();
            request.set("model", model(group.get("model"), file.getParent()));
            request.set("frames", group.get("frames"));
            JsonNode cases = group.get("cases");
            cases.forEach(c -> request.withArray("q").add(c.get("q")));
            count += cases.size();
            String where = file.getFileName() + " groups[" + g + "]";
            for (int k = 0; k < cases.size(); k++) {
                int index = k;
                JsonNode c = cases.get(k);
                tests.add(DynamicTest.dynamicTest(c.get("id").asText(), () -> {
                    JsonNode result = Conformance.respond(JSON.writeValueAsString(request))
                            .get("results")
                            .get(index);
                    checkCase(c, result, group.get("frames").size(), tol, where);
                }));
            }
        }
        assertEquals(root.get("number_of_cases").intValue(), count, file + ": number_of_cases");
        return DynamicContainer.dynamicContainer(file.getFileName().toString(), tests);
    }

    /** The model with a relative URDF path made absolute against {@code dir}. */
    private static JsonNode model(JsonNode model, Path dir) {
        ObjectNode copy = model.deepCopy();
        if (copy.has("urdf")) {
            ObjectNode urdf = (ObjectNode) copy.get("urdf");
            urdf.put(
                    "path",
                    dir.resolve(urdf.get("path").textValue()).normalize().toString());
        }
        return copy;
    }

    private static void checkCase(JsonNode c, JsonNode result, int frames, double tol, String where) {
        String id = where + " " + c.get("id").asText();
        assertEquals(frames, c.get("frames").size(), id + ": the case has one entry per frame of its group");
        assertEquals(frames, result.get("frames").size(), id + ": one answer per frame");
        for (int f = 0; f < frames; f++) {
            for (String quantity : QUANTITIES) {
                JsonNode expected = c.get("frames").get(f).get(quantity);
                Fixtures.assertClose(
                        Fixtures.rowMajor(expected),
                        Fixtures.rowMajor(result.get("frames").get(f).get(quantity)),
                        expected.get(0).size(),
                        tol,
                        id + " frames[" + f + "] " + quantity);
            }
        }
    }
}
