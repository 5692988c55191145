package io.github.diffkin;

import static org.junit.jupiter.api.Assertions.assertEquals;
import static org.junit.jupiter.api.Assertions.assertThrows;
import static org.junit.jupiter.api.Assertions.assertTrue;

import com.fasterxml.jackson.databind.JsonNode;
import com.fasterxml.jackson.databind.ObjectMapper;
import com.fasterxml.jackson.databind.node.ArrayNode;
import com.fasterxml.jackson.databind.node.ObjectNode;
import java.io.IOException;
import java.nio.charset.StandardCharsets;
import java.nio.file.Files;
import java.nio.file.Path;
import java.util.LinkedHashMap;
import java.util.List;
import java.util.Map;
import java.util.Random;
import java.util.stream.Stream;
import org.junit.jupiter.api.Test;

/**
 * The sample robots of spec/export_samples.py exported by {@link ModelLoader#toUrdf}: every
 * built-in model, the model of every group of spec/vectors/*.json and the models of
 * spec/vectors/export/names.json. Each exported URDF reads back as the same robot. With the
 * system property {@value #DIR_PROPERTY} (make test-export sets it), each is also written there
 * with its variables and poses, for spec/check_exported_urdf.py to check with urdfdom's
 * check_urdf and Pinocchio.
 */
class ExportSamplesTest {
    static final String DIR_PROPERTY = "diffkin.export.dir";
    private static final Path VECTORS = Fixtures.repo().resolve("spec/vectors");
    private static final ObjectMapper JSON = new ObjectMapper();

    private static Map<String, Robot> samples() throws IOException {
        Map<String, Robot> samples = new LinkedHashMap<>();
        for (String name : ModelLoader.models()) {
            samples.put("model-" + name, ModelLoader.load(name));
        }
        List<Path> files;
        try (Stream<Path> listing = Files.list(VECTORS)) {
            files = listing.filter(p -> p.toString().endsWith(".json")).sorted().toList();
        }
        for (Path file : files) {
            JsonNode groups = JSON.readTree(file.toFile()).path("groups");
            String stem = file.getFileName().toString().replaceFirst("\\.json$", "");
            for (int g = 0; g < groups.size(); g++) {
                samples.put(
                        stem + "-" + (g + 1),
                        ModelLoader.loadJson(groups.get(g).get("model").toString(), file.toString(), VECTORS));
            }
        }
        JsonNode names =
                JSON.readTree(VECTORS.resolve("export/names.json").toFile()).get("models");
        for (int m = 0; m < names.size(); m++) {
            samples.put(
                    "names-" + (m + 1),
                    ModelLoader.loadJson(names.get(m).toString(), "spec/vectors/export/names.json"));
        }
        return samples;
    }

    private static boolean hasScrew(Robot robot) {
        for (int i = 0; i < robot.chainSize(); i++) {
            if (robot.chainJointType(i) == JointType.SCREW) {
                return true;
            }
        }
        return false;
    }

    @Test
    void everySampleExportsAndReadsBack() throws IOException {
        String dir = System.getProperty(DIR_PROPERTY, "");
        Path out = dir.isEmpty() ? null : Files.createDirectories(Path.of(dir));
        Random rng = new Random(2026);
        int written = 0;
        for (Map.Entry<String, Robot> sample : samples().entrySet()) {
            String label = sample.getKey();
            Robot robot = sample.getValue();
            if (hasScrew(robot)) {
                DiffkinException e = assertThrows(DiffkinException.class, () -> ModelLoader.toUrdf(robot), label);
                assertEquals("unsupported_joint", e.code(), label);
                continue;
            }
            String text = ModelLoader.toUrdf(robot);
            Robot again = ModelLoader.loadUrdf(text, null, "tool0", label + ".urdf");
            assertEquals(robot.variableNames(), again.variableNames(), label + ": variables read back");
            ArrayNode cases = JSON.createArrayNode();
            Workspace ws = robot.newWorkspace(), wsAgain = again.newWorkspace();
            for (int c = 0; c < 4; c++) {
                double[] q = new double[robot.dof()];
                for (int k = 0; c > 0 && k < q.length; k++) {
                    q[k] = robot.variableType(k) == JointType.PRISMATIC
                            ? rng.nextDouble() - 0.5
                            : Math.PI * (2 * rng.nextDouble() - 1);
                }
                double[] T = robot.fk(q, ws, new double[16]);
                Fixtures.assertClose(T, again.fk(q, wsAgain, new double[16]), 4, 1e-9, label + ": pose read back");
                ObjectNode entry = cases.addObject();
                ArrayNode qNode = entry.putArray("q");
                for (double x : q) {
                    qNode.add(x);
                }
                ArrayNode rows = entry.putArray("T");
                for (int r = 0; r < 4; r++) {
                    ArrayNode row = rows.addArray();
                    for (int col = 0; col < 4; col++) {
                        row.add(T[4 * r + col]);
                    }
                }
            }
            if (out != null) {
                ObjectNode sidecar = JSON.createObjectNode().put("tip", "tool0");
                ArrayNode variables = sidecar.putArray("variables");
                robot.variableNames().forEach(variables::add);
                sidecar.set("cases", cases);
                Files.writeString(out.resolve(label + ".urdf"), text, StandardCharsets.UTF_8);
                Files.writeString(
                        out.resolve(label + ".json"), JSON.writeValueAsString(sidecar), StandardCharsets.UTF_8);
            }
            written++;
        }
        assertTrue(written >= 20, "exported " + written + " samples");
    }
}
