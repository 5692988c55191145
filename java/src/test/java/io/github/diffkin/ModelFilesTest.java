package io.github.diffkin;

import static org.junit.jupiter.api.Assertions.assertFalse;
import static org.junit.jupiter.api.Assertions.assertTrue;

import java.io.IOException;
import java.nio.file.Files;
import java.nio.file.Path;
import java.util.List;
import java.util.stream.Stream;
import org.junit.jupiter.api.DynamicTest;
import org.junit.jupiter.api.TestFactory;

/** Every built-in model of models/ loads, and its PoE descriptions agree with it. */
class ModelFilesTest {
    private static final Path MODELS = Fixtures.repo().resolve("models");

    @TestFactory
    Stream<DynamicTest> modelsLoad() throws IOException {
        List<Path> files;
        try (Stream<Path> paths = Files.list(MODELS)) {
            files = paths.filter(p -> p.toString().endsWith(".json")).sorted().toList();
        }
        assertFalse(files.isEmpty(), "no model files in " + MODELS);
        return files.stream().map(file -> DynamicTest.dynamicTest(file.getFileName().toString(), () -> {
            Robot robot = ModelLoader.load(file);
            assertTrue(robot.dof() > 0);
            double[] q = new double[robot.dof()];
            for (int i = 0; i < q.length; i++) {
                q[i] = 0.3 + 0.1 * i;
            }
            for (PoeForm form : PoeForm.values()) {
                KinematicsProperties.assertSameKinematics(robot, robot.toPoe(form), q, 1e-9);
            }
        }));
    }
}
