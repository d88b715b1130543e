// twip report.html (docs/viewer.md): report.md's text (#twip-markdown, the same string the
// report wrote to report.md) rendered by marked; every table sortable by a click on its header
// (numbers by value, text alphabetically; a second click reverses); a wide table scrolls in
// its own box, so the page never scrolls sideways.
(function () {
  'use strict';
  const markdown = JSON.parse(document.getElementById('twip-markdown').textContent);
  document.getElementById('report').innerHTML = marked.parse(markdown, { gfm: true });
  const number = (text) => {
    const v = Number(text.replace(/[−–]/g, '-').replace(/[^0-9eE.+-]/g, ''));
    return text.trim() === '' || !/[0-9]/.test(text) || Number.isNaN(v) ? null : v;
  };
  function sortBy(table, column, th) {
    const body = table.tBodies[0];
    const rows = Array.from(body.rows);
    const descending = th.dataset.sort === 'ascending';
    for (const h of table.tHead.rows[0].cells) delete h.dataset.sort;
    th.dataset.sort = descending ? 'descending' : 'ascending';
    const key = (row) => (row.cells[column] ? row.cells[column].textContent : '');
    const numeric = rows.every((r) => key(r).trim() === '' || number(key(r)) !== null);
    rows.sort((a, b) => {
      const x = key(a), y = key(b);
      const c = numeric ? (number(x) ?? -Infinity) - (number(y) ?? -Infinity) : x.localeCompare(y);
      return descending ? -c : c;
    });
    rows.forEach((r) => body.appendChild(r));
  }
  for (const table of document.querySelectorAll('table')) {
    if (!table.tHead || !table.tBodies.length) continue;
    Array.from(table.tHead.rows[0].cells).forEach((th, column) => {
      th.classList.add('sortable');
      th.title = 'sort by this column';
      th.addEventListener('click', () => sortBy(table, column, th));
    });
    const box = document.createElement('div');
    box.className = 'table-box';
    table.parentNode.insertBefore(box, table);
    box.appendChild(table);
  }
  document.body.dataset.ready = '1';
})();
