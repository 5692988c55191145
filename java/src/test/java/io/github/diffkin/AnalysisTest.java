package io.github.diffkin;

import static org.junit.jupiter.api.Assertions.assertEquals;
import static org.junit.jupiter.api.Assertions.assertFalse;
import static org.junit.jupiter.api.Assertions.assertThrows;
import static org.junit.jupiter.api.Assertions.assertTrue;

import com.fasterxml.jackson.databind.JsonNode;
import com.fasterxml.jackson.databind.ObjectMapper;
import java.io.IOException;
import java.nio.file.Files;
import java.nio.file.Path;
import java.util.ArrayList;
import java.util.List;
import java.util.Random;
import java.util.stream.Stream;
import org.junit.jupiter.api.DynamicTest;
import org.junit.jupiter.api.Test;
import org.junit.jupiter.api.TestFactory;

/**
 * {@link Analysis}: the manipulability vectors of spec/vectors/analysis (from roboticstoolbox
 * and numpy closed forms), closed forms of the planar 2R, {@link Analysis#check} passing on
 * every model and failing on a Jacobian in the wrong frame, and input errors.
 */
class AnalysisTest {
    private static final ObjectMapper JSON = new ObjectMapper();
    private static final Path VECTORS = Fixtures.repo().resolve("spec/vectors/analysis");
    private static final Path MODELS = Fixtures.repo().resolve("models");
    private static final double L1 = 1.0, L2 = 0.8;

    @TestFactory
    Stream<DynamicTest> manipulabilityVectors() throws IOException {
        JsonNode root = JSON.readTree(VECTORS.resolve("manipulability.json").toFile());
        assertEquals("diffkin-analysis-vectors/1", root.get("schema").asText());
        double tol = root.get("tolerance").get("abs").doubleValue();
        List<DynamicTest> tests = new ArrayList<>();
        int count = 0;
        for (JsonNode group : root.get("groups")) {
            Robot robot = ModelLoader.loadJson(group.get("model").toString(), "manipulability.json");
            for (JsonNode c : group.get("cases")) {
                count++;
                tests.add(DynamicTest.dynamicTest(c.get("id").asText(), () -> checkManipulabilityCase(robot, c, tol)));
            }
        }
        assertEquals(root.get("number_of_cases").intValue(), count);
        return tests.stream();
    }

    private static void checkManipulabilityCase(Robot robot, JsonNode c, double tol) {
        String id = c.get("id").asText();
        int n = robot.dof();
        double[] q = Fixtures.rowMajor(JSON.createArrayNode().add(c.get("q")));
        double[] J = robot.jacobian(q, Frame.HYBRID, Order.WV, robot.newWorkspace(), new double[6 * n]);
        Fixtures.assertClose(Fixtures.rowMajor(c.get("J_hybrid")), J, n, tol, id + " J_hybrid");
        for (JsonNode task : c.get("tasks")) {
            JsonNode part = task.get("part");
            double length =
                    task.get("length").isNull() ? 1.0 : task.get("length").doubleValue();
            for (Analysis.Measure measure : Analysis.Measure.values()) {
                double value;
                if (part.isTextual()) {
                    value = Analysis.manipulability(J, n, measure, Analysis.Part.of(part.asText()), length);
                } else {
                    int k = part.size();
                    double[] A = new double[k * n];
                    for (int t = 0; t < k; t++) {
                        System.arraycopy(J, n * part.get(t).intValue(), A, n * t, n);
                    }
                    value = Analysis.measure(A, k, n, measure);
                }
                JsonNode expected = task.get("measures").get(measure.id());
                String what = id + " " + part + " " + measure.id();
                if (expected.isNull()) {
                    assertTrue(
                            measure == Analysis.Measure.CONDITION ? value > 1e12 : value < 1e-4, what + ": " + value);
                } else {
                    assertEquals(expected.doubleValue(), value, tol, what);
                }
            }
            if (part.isTextual()) {
                double[] s = Analysis.singularValues(J, n, Analysis.Part.of(part.asText()), length);
                JsonNode expected = task.get("singular_values");
                assertEquals(expected.size(), s.length, id);
                for (int i = 0; i < s.length; i++) {
                    assertEquals(expected.get(i).doubleValue(), s[i], tol, id + " singular value " + i);
                }
                JsonNode condition = task.get("measures").get("condition");
                if (!condition.isNull()) {
                    assertEquals(
                            condition.doubleValue(),
                            Analysis.conditionNumber(J, n, Analysis.Part.of(part.asText()), length),
                            tol,
                            id);
                }
            }
        }
    }

    @Test
    void planarArmMeasuresAreTheClosedForms() {
        Robot arm = ModelLoader.load(MODELS.resolve("planar2r.json"));
        double q2 = -0.3;
        double[] J = arm.jacobian(new double[] {0.5, q2}, Frame.HYBRID, Order.WV, arm.newWorkspace(), new double[12]);
        double expected = L1 * L2 * Math.abs(Math.sin(q2));
        // The translational rows include v_z = 0: the measure is that of the two directions reached.
        assertEquals(
                expected,
                Analysis.manipulability(J, 2, Analysis.Measure.YOSHIKAWA, Analysis.Part.TRANSLATIONAL),
                1e-15);
        double[] xy = new double[4];
        System.arraycopy(J, 2 * Twist.LINEAR, xy, 0, 4);
        assertEquals(expected, Analysis.measure(xy, 2, 2, Analysis.Measure.YOSHIKAWA), 1e-15);
        double[] stretched =
                arm.jacobian(new double[] {0.5, 0.0}, Frame.HYBRID, Order.WV, arm.newWorkspace(), new double[12]);
        assertEquals(
                0.0,
                Analysis.manipulability(stretched, 2, Analysis.Measure.MIN_SINGULAR_VALUE, Analysis.Part.TRANSLATIONAL),
                1e-15);
        assertTrue(Analysis.conditionNumber(stretched, 2, Analysis.Part.TRANSLATIONAL, 1.0) > 1e15);
        assertEquals(
                0.0,
                Analysis.manipulability(stretched, 2, Analysis.Measure.ISOTROPY, Analysis.Part.TRANSLATIONAL),
                1e-7);
    }

    @Test
    void characteristicLengthRemovesTheUnitOfLength() {
        Robot puma = ModelLoader.load(MODELS.resolve("puma560.json"));
        double[] q = {0.2, -0.6, 0.9, 0.3, 0.7, -0.4};
        double[] J = puma.jacobian(q, Frame.HYBRID, Order.WV, puma.newWorkspace(), new double[36]);
        double[] mm = J.clone();
        for (int i = 6 * Twist.LINEAR; i < 36; i++) {
            mm[i] *= 1000;
        }
        for (Analysis.Measure measure : Analysis.Measure.values()) {
            double metres = Analysis.manipulability(J, 6, measure, Analysis.Part.FULL, 0.5);
            double millimetres = Analysis.manipulability(mm, 6, measure, Analysis.Part.FULL, 500.0);
            assertEquals(metres, millimetres, 1e-9 * Math.abs(metres), measure.id());
        }
    }

    @TestFactory
    Stream<DynamicTest> checkPassesOnEveryModel() throws IOException {
        List<Path> paths;
        try (Stream<Path> files = Files.list(MODELS)) {
            paths = files.filter(p -> p.toString().endsWith(".json")).sorted().toList();
        }
        assertFalse(paths.isEmpty());
        return paths.stream()
                .map(path -> DynamicTest.dynamicTest(path.getFileName().toString(), () -> {
                    Robot robot = ModelLoader.load(path);
                    Random rng = new Random(7);
                    for (int trial = 0; trial < 3; trial++) {
                        double[] q = new double[robot.dof()];
                        for (int i = 0; i < q.length; i++) {
                            q[i] = (2 * rng.nextDouble() - 1) * Math.PI;
                        }
                        Analysis.CheckReport report = Analysis.check(robot, q);
                        assertTrue(report.passed(), report.toString());
                        assertEquals(3, report.entries().size());
                    }
                }));
    }

    @Test
    void checkCatchesASpaceJacobianGivenAsHybrid() {
        Robot puma = ModelLoader.load(MODELS.resolve("puma560.json"));
        double[] q = {0.1, -0.5, 0.8, 0.3, 0.6, -0.2};
        Analysis.JacobianFunction space =
                x -> puma.jacobian(x, Frame.SPACE, Order.WV, puma.newWorkspace(), new double[36]);
        Analysis.CheckReport wrong = Analysis.check(puma, q, space, Frame.HYBRID, Order.WV, 0);
        assertFalse(wrong.passed());
        assertTrue(wrong.toString().contains("FAIL"));
        Analysis.CheckReport identified = Analysis.check(puma, q, space, null, Order.WV, 0);
        assertTrue(identified.passed());
        assertEquals(List.of("space/wv"), identified.matches());
        Analysis.JacobianFunction hybridVw =
                x -> puma.jacobian(x, Frame.HYBRID, Order.VW, puma.newWorkspace(), new double[36]);
        assertEquals(
                List.of("hybrid/vw"),
                Analysis.check(puma, q, hybridVw, null, Order.WV, 0).matches());
        assertTrue(Analysis.check(puma, q, hybridVw, Frame.HYBRID, Order.VW, 0).passed());
    }

    @Test
    void stepsFollowTheJointType() {
        Robot stanford = ModelLoader.load(MODELS.resolve("stanford.json"));
        double[] steps = Analysis.defaultSteps(stanford);
        assertEquals(Analysis.PRISMATIC_STEP, steps[2]);
        assertEquals(Analysis.REVOLUTE_STEP, steps[0]);
        Analysis.CheckReport report = Analysis.check(stanford, new double[] {0.1, 0.2, 0.6, 0.3, 0.4, 0.5});
        assertTrue(report.passed(), report.toString());
        double[] tolerances = report.entries().get(0).tolerances();
        assertTrue(tolerances[2] < tolerances[0]);
    }

    @Test
    void badInputRaisesStableCodes() {
        double[] J = new double[36];
        assertEquals(
                "unknown_measure",
                assertThrows(DiffkinException.class, () -> Analysis.Measure.of("volume"))
                        .code());
        assertEquals(
                "unknown_part",
                assertThrows(DiffkinException.class, () -> Analysis.Part.of("linear"))
                        .code());
        assertEquals(
                "out_of_range",
                assertThrows(
                                DiffkinException.class,
                                () -> Analysis.manipulability(
                                        J, 6, Analysis.Measure.YOSHIKAWA, Analysis.Part.FULL, 0.0))
                        .code());
        assertEquals(
                "wrong_shape",
                assertThrows(
                                DiffkinException.class,
                                () -> Analysis.manipulability(
                                        new double[30], 6, Analysis.Measure.YOSHIKAWA, Analysis.Part.FULL))
                        .code());
        double[] bad = J.clone();
        bad[4] = Double.NaN;
        assertEquals(
                "non_finite",
                assertThrows(
                                DiffkinException.class,
                                () -> Analysis.manipulability(bad, 6, Analysis.Measure.ISOTROPY, Analysis.Part.FULL))
                        .code());
        Robot puma = ModelLoader.load(MODELS.resolve("puma560.json"));
        assertEquals(
                "q_shape",
                assertThrows(DiffkinException.class, () -> Analysis.check(puma, new double[5]))
                        .code());
        assertEquals(
                "wrong_shape",
                assertThrows(
                                DiffkinException.class,
                                () -> Analysis.check(
                                        puma, new double[6], x -> new double[30], Frame.SPACE, Order.WV, 0))
                        .code());
        assertEquals(
                "out_of_range",
                assertThrows(
                                DiffkinException.class,
                                () -> Analysis.check(puma, new double[6], null, null, Order.WV, -1))
                        .code());
    }
}
