"""Classroom mode (`screwlab classroom`): one teacher leads from a console, the students follow on their own
tabs, each served by a worker process.

- hub.py: the teacher's process and the students' workers exchange small JSON messages (127.0.0.1, a secret).
- follow.py: what a tab shows (page, parameters, control values) as plain data, read and applied.
- session.py: the class as the teacher's process keeps it: join code, roster, the question and the answers.
- student.py: a worker's part: the join page, following, the class panel, answering.
- console.py: the teacher's console: pacing, camera, projector style, asking the class, results.
- cli.py: the `screwlab classroom` command.
"""
